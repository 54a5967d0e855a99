#include "testkit/pair_fixture.h"

#include <cstdio>
#include <cstdlib>

namespace charmix::testing {

SegmentedPair* makeSegmentedPair(const std::string& sourceFile, const std::string& targetFile) {
  auto* p = new SegmentedPair();
  const std::string bin = CHARMIX_BIN_DIR, data = std::string(CHARMIX_TEST_DATA) + "/characters/";
  p->sourceRig = p->dir.file("source/rig.json");
  p->targetRig = p->dir.file("target/rig.json");
  p->correspondence = p->dir.file("correspondence.json");
  std::string err;
  auto run = [&](const std::string& cmd) {
    if (runCommand(cmd, nullptr, &err) != 0) {
      std::fprintf(stderr, "fixture failed: %s\n%s\n", cmd.c_str(), err.c_str());
      std::abort();
    }
  };
  run(bin + "/charmix-segment " + data + sourceFile + " -o " + p->dir.file("source") + " --no-preview");
  run(bin + "/charmix-segment " + data + targetFile + " -o " + p->dir.file("target") + " --no-preview");
  run(bin + "/charmix-correspond " + p->sourceRig + " " + p->targetRig + " -o " + p->correspondence);
  return p;
}

}  // namespace charmix::testing
