// Degenerate characters that segment accepts but no level set can hold: every vertex on
// one line (and so in one plane) a hundred-thousandth of a unit long, a character a
// millionth of a unit tall. charmix-voxelize must
// refuse each with exit 2 and one line naming the rig file and the field, and write no
// parts file (OpenVDB refused to build their transforms, and that left as "internal error").
#include <gtest/gtest.h>

#include <filesystem>

#include "reliability/reliability_kit.h"
#include "testkit/temp_dir.h"

namespace charmix {
namespace {

namespace fs = std::filesystem;
using testing::ProcCharacter;
using testing::TempDir;

struct Degenerate {
  std::string name;
  ProcCharacter character;
};

std::vector<Degenerate> degenerateCharacters() {
  std::vector<Degenerate> out;
  // Every part collapsed onto its bone's segment: all vertices on the Y axis.
  ProcCharacter line = testing::threeJointChain();
  for (testing::ProcPart& p : line.parts) {
    p.radius = 0;
    p.from.x = p.to.x = p.from.z = p.to.z = 0;
  }
  out.push_back({"all vertices on one line, 2.6e-5 long", testing::scaled(line, 1e-5)});
  // The whole character a millionth of a unit tall.
  out.push_back({"a millionth of a unit tall", testing::scaled(testing::threeJointChain(), 1e-6)});
  return out;
}

TEST(DegenerateCharacter, VoxelizeRefusesItNamingTheFileAndField) {
  for (const Degenerate& d : degenerateCharacters()) {
    SCOPED_TRACE(d.name);
    TempDir dir;
    testing::writeProceduralGltf(d.character, dir.file("c.gltf"));
    testing::Run seg = testing::runBounded(
        testing::exe("segment") + " c.gltf -o c --no-preview --quiet", 60, dir.path());
    ASSERT_EQ(seg.code, 0) << "segment refused it already: " << seg.err;
    testing::Run vox = testing::runBounded(
        testing::exe("voxelize") + " c/rig.json -o c/parts.vdb --quiet", 60, dir.path());
    EXPECT_EQ(vox.code, 2) << vox.err;
    EXPECT_EQ(std::count(vox.err.begin(), vox.err.end(), '\n'), 1) << vox.err;
    EXPECT_NE(vox.err.find("c/rig.json: rest.bounds: "), std::string::npos) << vox.err;
    EXPECT_EQ(vox.err.find("internal error"), std::string::npos) << vox.err;
    EXPECT_FALSE(fs::exists(dir.file("c/parts.vdb")));
    EXPECT_TRUE(testing::tempLeftovers(dir.path()).empty());
  }
}

}  // namespace
}  // namespace charmix
