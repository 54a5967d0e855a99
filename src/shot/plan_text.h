/// @file plan_text.h
/// @brief Which strings a shot's plan may carry, and how each back end quotes them.
///
/// Every string of a plan (paths, clip specs, descriptions, the shot's own path, the
/// working folder) ends up in build.ninja, in a Makefile and in Slurm job scripts. Each of
/// those languages has characters it cannot quote: a newline ends a ninja binding, a make
/// rule and an `#SBATCH` line alike, and make has no escape for `;`, `=`, `|`, `%`, its
/// wildcards or `(` (archive members) in a file name. Such strings are refused when the
/// shot is planned; everything else is escaped for the language it is written into, so
/// no string read from a shot ever runs as a command.
#pragma once

#include <string>

namespace charmix {

/// Why `word` cannot stand on a command line of any back end (a control character: a
/// newline, a carriage return, a tab, NUL, DEL), or empty when it can.
std::string unplannableWord(const std::string& word);

/// Why `path` cannot be written as a file name of a ninja build line and a make rule, or
/// empty when it can: unplannableWord(), or one of `; = | % * ? [ ] ( ) \`, a leading
/// `~` or a trailing `&`.
std::string unplannablePath(const std::string& path);

/// `text` with each control character written as `\n`, `\r`, `\t` or `\xNN`, so a message
/// quoting it stays on one line.
std::string visibleText(const std::string& text);

/// A path in a ninja build line: `$`, space and `:` escaped with `$`.
std::string ninjaPath(const std::string& path);
/// A ninja binding's value (a command, a description): `$` doubled.
std::string ninjaValue(const std::string& value);
/// A path in a make rule's targets or prerequisites: space, `:` and `#` escaped with a
/// backslash, `$` doubled.
std::string makePath(const std::string& path);
/// A shell line as a make recipe line: `$` doubled (make expands recipes before the shell).
std::string makeRecipe(const std::string& shellLine);
/// Why `value` cannot be an `#SBATCH --option=VALUE` value (a control character or a `"`),
/// or empty when it can.
std::string unsbatchableValue(const std::string& value);
/// An `#SBATCH --option=VALUE` value, in double quotes: sbatch splits these lines at spaces
/// and ends them at `#` outside quotes, and does not read backslash escapes.
std::string sbatchValue(const std::string& value);

}  // namespace charmix
