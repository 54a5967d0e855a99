// A full disk and a file size limit: every stage, writing over the good outputs of an
// earlier run, must exit 4 with one line naming the file, leave each earlier output byte
// for byte as it was and leave no temporary behind. The limit is `ulimit -f` with SIGXFSZ
// ignored (each write then fails with EFBIG instead of killing the process), at no bytes
// and at half the largest output (a write cut short inside a library's writer); the full
// disk is a tmpfs filled to its last byte.
#include <gtest/gtest.h>

#include <sys/mount.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>

#include "reliability/reliability_kit.h"
#include "testkit/temp_dir.h"

namespace charmix {
namespace {

namespace fs = std::filesystem;
using testing::exe;
using testing::readText;
using BoundedRun = testing::Run;
using testing::runBounded;
using testing::TempDir;

struct StageRun {
  std::string name;
  std::string command;               ///< run in a copy of the base chain
  std::vector<std::string> outputs;  ///< every file it writes, relative to that copy
};

std::vector<StageRun> stageRuns() {
  return {
      {"segment", exe("segment") + " src.gltf -o src --quiet",
       {"src/rig.json", "src/rest.ply", "src/parts.png"}},
      {"voxelize", exe("voxelize") + " src/rig.json -o src/parts.vdb --resolution 32 --quiet",
       {"src/parts.vdb"}},
      {"correspond",
       exe("correspond") + " src/rig.json dst/rig.json -o corr.json --image corr.png --quiet",
       {"corr.json", "corr.png"}},
      {"unify", exe("unify") + " corr.json --t 0.5 -o unified.json --export-rig rig.glb --quiet",
       {"unified.json", "rig.glb"}},
      {"pose", exe("pose") + " unified.json -o pose.json --quiet", {"pose.json"}},
      {"blend", exe("blend") + " --pose pose.json -o frame.vdb --mesh frame.ply --quiet",
       {"frame.vdb", "frame.ply"}},
      {"render",
       exe("render") + " frame.vdb -o frame.exr --preview frame.png --width 32 --height 18 --spp 1 --quiet",
       {"frame.exr", "frame.rgba.exr", "frame.png"}},
  };
}

std::map<std::string, std::string> snapshot(const std::string& dir, const StageRun& s) {
  std::map<std::string, std::string> bytes;
  for (const std::string& o : s.outputs) bytes[o] = readText(dir + "/" + o);
  return bytes;
}

// The outcome every limited run must have: exit 4, one line naming an output, the earlier
// outputs unchanged, no temporaries.
void expectRefusedWrite(const BoundedRun& r, const std::string& dir, const StageRun& s,
                        const std::map<std::string, std::string>& before) {
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  bool named = false;
  for (const std::string& o : s.outputs) named = named || r.err.find(o) != std::string::npos;
  EXPECT_TRUE(named) << "no output named: " << r.err;
  for (const auto& [o, b] : before) EXPECT_TRUE(readText(dir + "/" + o) == b) << o << " changed";
  EXPECT_TRUE(testing::tempLeftovers(dir).empty());
}

TEST(FullDisk, EveryStageUnderAFileSizeLimitExitsFourAndKeepsTheOldFiles) {
  for (const StageRun& s : stageRuns()) {
    SCOPED_TRACE(s.name);
    TempDir d;
    const std::string dir = d.file("c");
    testing::copyTree(testing::baseChain(), dir);
    BoundedRun good = runBounded(s.command, 120, dir);  // every output present, written by charmix
    ASSERT_EQ(good.code, 0) << good.err;
    const std::map<std::string, std::string> before = snapshot(dir, s);
    size_t largest = 0;
    for (const auto& [o, b] : before) largest = std::max(largest, b.size());
    ASSERT_GT(largest, 2048u) << "the half-size limit would be no limit at all";
    for (size_t kib : {size_t(0), largest / 2048}) {
      SCOPED_TRACE("ulimit -f " + std::to_string(kib));
      // The stage's stderr goes through a pipe: the limit would also stop it writing its
      // message into a file.
      BoundedRun r = runBounded("bash -c 'set -o pipefail; (trap \"\" XFSZ; ulimit -f " +
                                    std::to_string(kib) + "; exec " + s.command +
                                    ") 2>&1 >/dev/null | cat >&2'",
                                120, dir);
      expectRefusedWrite(r, dir, s, before);
    }
  }
}

// Needs root for mount(2); elsewhere the test says why it did not run.
TEST(FullDisk, EveryStageOnAFullTmpfsExitsFourAndKeepsTheOldFiles) {
  TempDir d;
  const std::string dir = d.file("c");
  fs::create_directories(dir);
  if (::mount("tmpfs", dir.c_str(), "tmpfs", 0, "size=8m") != 0)
    GTEST_SKIP() << "cannot mount a tmpfs here (not root?): " << std::strerror(errno);
  struct Unmount {
    std::string dir;
    ~Unmount() { ::umount2(dir.c_str(), MNT_DETACH); }
  } unmount{dir};
  testing::copyTree(testing::baseChain(), dir);
  std::vector<std::map<std::string, std::string>> before;
  for (const StageRun& s : stageRuns()) {
    BoundedRun good = runBounded(s.command, 120, dir);
    ASSERT_EQ(good.code, 0) << s.name << ": " << good.err;
  }
  for (const StageRun& s : stageRuns()) before.push_back(snapshot(dir, s));
  // Fill the rest of the tmpfs to its last byte.
  BoundedRun fill = runBounded("dd if=/dev/zero of=filler bs=4096 2>/dev/null; dd if=/dev/zero of=filler2 bs=1 2>/dev/null; true",
                        120, dir);
  ASSERT_EQ(fill.code, 0);
  ASSERT_EQ(fs::space(dir).available, 0u);
  const std::vector<StageRun> runs = stageRuns();
  for (size_t i = 0; i < runs.size(); ++i) {
    SCOPED_TRACE(runs[i].name);
    expectRefusedWrite(runBounded(runs[i].command, 120, dir), dir, runs[i], before[i]);
  }
}

}  // namespace
}  // namespace charmix
