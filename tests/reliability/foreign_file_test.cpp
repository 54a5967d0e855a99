// A file charmix did not write, where a stage would write its output: every writer must
// refuse to replace it without --force (exit 4, one line naming the file and --force, the
// file unchanged) and replace it with --force. The user's file holds every word an earlier
// check took for proof ("surface", "charmix", the format tags), so only a real charmix
// file passes.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "reliability/reliability_kit.h"
#include "testkit/temp_dir.h"

namespace charmix {
namespace {

using testing::exe;
using testing::readText;
using testing::runBounded;
using testing::TempDir;
using testing::writeText;

struct Writer {
  std::string name, command, output;
};

std::vector<Writer> writers() {
  return {
      {"segment parts.png", exe("segment") + " src.gltf -o src --quiet", "src/parts.png"},
      {"voxelize", exe("voxelize") + " src/rig.json -o src/parts.vdb --resolution 32 --quiet",
       "src/parts.vdb"},
      {"correspond --image",
       exe("correspond") + " src/rig.json dst/rig.json -o corr.json --image corr.png --quiet",
       "corr.png"},
      {"unify --export-rig",
       exe("unify") + " corr.json --t 0.5 -o unified.json --export-rig rig.glb --quiet", "rig.glb"},
      {"blend", exe("blend") + " --pose pose.json -o frame.vdb --mesh frame.ply --quiet",
       "frame.vdb"},
      {"blend --mesh", exe("blend") + " --pose pose.json -o frame.vdb --mesh frame.ply --quiet",
       "frame.ply"},
      {"render", exe("render") + " frame.vdb -o frame.exr --width 32 --height 18 --spp 1 --quiet",
       "frame.exr"},
      {"render --preview",
       exe("render") + " frame.vdb -o frame.exr --preview frame.png --width 32 --height 18 --spp 1 --quiet",
       "frame.png"},
  };
}

const std::string kUserFile =
    "my notes: surface, charmix, charmix:version, tEXtSoftware charmix, charmix.parts/1,\n"
    "comment charmix, \"generator\":\"charmix\" - not a file charmix wrote\n";

TEST(ForeignFile, EveryWriterRefusesToReplaceItWithoutForce) {
  for (const Writer& w : writers()) {
    SCOPED_TRACE(w.name);
    TempDir d;
    const std::string dir = d.file("c");
    testing::copyTree(testing::baseChain(), dir);
    writeText(dir + "/" + w.output, kUserFile);
    testing::Run r = runBounded(w.command, 120, dir);
    EXPECT_EQ(r.code, 4) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(w.output + ": exists and was not written by charmix; pass --force"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(readText(dir + "/" + w.output), kUserFile);
    r = runBounded(w.command + " --force", 120, dir);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(readText(dir + "/" + w.output), kUserFile);
    // Written by charmix now: the next run replaces it without --force.
    r = runBounded(w.command, 120, dir);
    EXPECT_EQ(r.code, 0) << r.err;
  }
}

}  // namespace
}  // namespace charmix
