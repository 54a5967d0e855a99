// charmix-voxelize on bad input: a clear one-line error, a distinct exit code, no .vdb.
#include <gtest/gtest.h>

#include <filesystem>

#include "testkit/procedural_gltf.h"
#include "testkit/temp_dir.h"

namespace charmix {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

const std::string kBin = std::string(CHARMIX_BIN_DIR);

struct Outcome {
  int code;
  std::string err;
};

Outcome voxelize(const std::string& args) {
  Outcome r;
  r.code = testing::runCommand(kBin + "/charmix-voxelize " + args, nullptr, &r.err);
  return r;
}

/// A segmented procedural character in `dir`/seg.
void segmented(const TempDir& dir) {
  testing::writeProceduralGltf(testing::threeJointChain(), dir.file("c.gltf"));
  ASSERT_EQ(testing::runCommand(kBin + "/charmix-segment " + dir.file("c.gltf") + " -o " +
                                    dir.file("seg") + " --no-preview",
                                nullptr, nullptr),
            0);
}

void expectNoVdbLeft(const TempDir& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir.path()))
    EXPECT_TRUE(e.path().extension() != ".vdb" && e.path().string().find(".tmp") == std::string::npos)
        << "left behind: " << e.path();
}

TEST(VoxelizeBadInput, MissingRig) {
  TempDir d;
  Outcome r = voxelize(d.file("nope/rig.json") + " -o " + d.file("parts.vdb"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("nope/rig.json"), std::string::npos) << r.err;
  expectNoVdbLeft(d);
}

TEST(VoxelizeBadInput, CorruptRigNamesTheField) {
  TempDir d;
  segmented(d);
  std::string text = testing::readText(d.file("seg/rig.json"));
  size_t at = text.find("\"head\": [");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 9, "\"head\": [\"x\",");
  testing::writeText(d.file("seg/rig.json"), text);
  Outcome r = voxelize(d.file("seg/rig.json") + " -o " + d.file("parts.vdb"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bones[0].head"), std::string::npos) << r.err;
  expectNoVdbLeft(d);

  testing::writeText(d.file("seg/rig.json"), "{\"format\": \"charmix.rig/1\", \"name\": ");
  r = voxelize(d.file("seg/rig.json") + " -o " + d.file("parts.vdb"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("invalid JSON"), std::string::npos) << r.err;
  expectNoVdbLeft(d);
}

TEST(VoxelizeBadInput, TruncatedMesh) {
  TempDir d;
  segmented(d);
  std::string ply = testing::readText(d.file("seg/rest.ply"));
  testing::writeText(d.file("seg/rest.ply"), ply.substr(0, ply.size() * 2 / 3));
  Outcome r = voxelize(d.file("seg/rig.json") + " -o " + d.file("parts.vdb"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("rest.ply"), std::string::npos) << r.err;
  expectNoVdbLeft(d);
}

TEST(VoxelizeBadInput, ResolutionOutOfRange) {
  TempDir d;
  segmented(d);
  for (const char* res : {"16", "513", "abc"}) {
    Outcome r = voxelize(d.file("seg/rig.json") + " -o " + d.file("parts.vdb") + " --resolution " + res);
    EXPECT_EQ(r.code, 2) << res;
    EXPECT_NE(r.err.find("--resolution"), std::string::npos) << r.err;
  }
  expectNoVdbLeft(d);
}

TEST(VoxelizeBadInput, UnwritableOutputFailsWithWriteCode) {
  TempDir d;
  segmented(d);
  Outcome r = voxelize(d.file("seg/rig.json") + " -o " + d.file("no/such/folder/parts.vdb"));
  EXPECT_EQ(r.code, 4);
  EXPECT_NE(r.err.find("parts.vdb"), std::string::npos) << r.err;
  expectNoVdbLeft(d);
}

TEST(VoxelizeOutput, WritesGridsAndRefusesForeignFiles) {
  TempDir d;
  segmented(d);
  testing::writeText(d.file("parts.vdb"), "user data");
  Outcome r = voxelize(d.file("seg/rig.json") + " -o " + d.file("parts.vdb"));
  EXPECT_EQ(r.code, 4);
  EXPECT_EQ(testing::readText(d.file("parts.vdb")), "user data");
  r = voxelize(d.file("seg/rig.json") + " -o " + d.file("parts.vdb") + " --force --quiet");
  EXPECT_EQ(r.code, 0) << r.err;
  // Its own output is replaced without --force.
  r = voxelize(d.file("seg/rig.json") + " -o " + d.file("parts.vdb") + " --resolution 64");
  EXPECT_EQ(r.code, 0) << r.err;
}

}  // namespace
}  // namespace charmix
