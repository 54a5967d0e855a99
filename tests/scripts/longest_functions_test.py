#!/usr/bin/env python3
"""scripts/longest-functions on a sample whose definitions' lengths are known: braces
in literals, comments and macros, constructor initialiser braces, operators, templates,
a lambda variable, an enum and extern "C" must not move or hide a definition."""
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "scripts", "longest-functions")
SAMPLE = os.path.join(HERE, "longest_functions_sample.cpp.in")
EXPECTED = [
    (9, "Foo<T>::bar", 22),
    (3, "S::S", 6),
    (3, "S::operator==", 10),
    (3, "cfun", 36),
    (2, "S2::~S2", 32),
    (1, "S::operator()", 9),
]

out = subprocess.run([sys.executable, SCRIPT, "-n", "20", SAMPLE], capture_output=True,
                     text=True, check=True).stdout
got = []
for line in out.splitlines():
    lines, name, where = line.split()
    got.append((int(lines), name, int(where.rsplit(":", 1)[1])))
if got != EXPECTED:
    sys.exit("expected %s\ngot      %s" % (EXPECTED, got))
over = subprocess.run([sys.executable, SCRIPT, "--over", "8", SAMPLE], capture_output=True, text=True)
if over.returncode != 1 or len(over.stdout.splitlines()) != 1:
    sys.exit("--over 8: expected exit 1 and one line, got %d:\n%s" % (over.returncode, over.stdout))
print("longest-functions: %d definitions as expected" % len(got))
