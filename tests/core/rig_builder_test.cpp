// Tails, frames and labels on tiny procedural characters, written as real glTF files and
// read back through the loader, whose right answers are known by construction.
#include <gtest/gtest.h>

#include "core/rig_builder.h"
#include "io/character_reader.h"
#include "testkit/procedural_gltf.h"
#include "testkit/temp_dir.h"

namespace charmix {
namespace {

using testing::ProcCharacter;
using testing::TempDir;

Character roundTrip(const ProcCharacter& pc, const TempDir& dir) {
  std::string path = dir.file("c.gltf");
  testing::writeProceduralGltf(pc, path);
  return loadCharacter(path);
}

void expectNear(Vec3 a, Vec3 b, double tol = 1e-5) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

void expectOrthonormalRightHanded(const Bone& b) {
  Vec3 x = b.frame.col(0), y = b.frame.col(1), z = b.frame.col(2);
  EXPECT_NEAR(length(x), 1, 1e-9) << b.name;
  EXPECT_NEAR(length(y), 1, 1e-9) << b.name;
  EXPECT_NEAR(dot(x, y), 0, 1e-9) << b.name;
  EXPECT_NEAR(dot(y, z), 0, 1e-9) << b.name;
  EXPECT_NEAR(determinant(b.frame), 1, 1e-9) << b.name;
  if (b.length > 0) expectNear(y, normalize(b.tail - b.head), 1e-9);
}

TEST(RigBuilder, ThreeJointChainTailsFramesAndLabels) {
  TempDir dir;
  Character ch = roundTrip(testing::threeJointChain(), dir);
  const Skeleton& sk = ch.skeleton;
  ASSERT_EQ(sk.size(), 3);
  EXPECT_EQ(sk.bones[0].name, "j0");
  EXPECT_EQ(sk.bones[2].parent, 1);
  EXPECT_EQ(sk.bones[2].level, 2);
  expectNear(sk.bones[0].tail, {0, 1, 0});
  expectNear(sk.bones[1].tail, {0, 2, 0});
  // Leaf: along the parent's direction to the far end of its part (y = 2.6).
  expectNear(sk.bones[2].tail, {0, 2.6, 0});
  EXPECT_NEAR(sk.bones[2].length, 0.6, 1e-5);
  for (const Bone& b : sk.bones) {
    expectOrthonormalRightHanded(b);
    expectNear(b.frame.col(0), {1, 0, 0}, 1e-9);  // straight up: world axes
    EXPECT_EQ(b.partVertices, 8);
  }
  // Each box's eight vertices belong to its bone.
  for (int v = 0; v < 24; ++v) EXPECT_EQ(ch.mesh.labels[v], v / 8);
  // Bone-local part box: x/z within the 0.1 radius, y from 0 to the segment length.
  EXPECT_NEAR(sk.bones[1].part.min.y, 0, 1e-5);
  EXPECT_NEAR(sk.bones[1].part.max.y, 1, 1e-5);
  EXPECT_NEAR(sk.bones[1].part.max.x, 0.1, 1e-5);
}

TEST(RigBuilder, BranchPicksContinuingChildAndLeavesExtend) {
  TempDir dir;
  Character ch = roundTrip(testing::branchingBiped(), dir);
  const Skeleton& sk = ch.skeleton;
  ASSERT_EQ(sk.size(), 7);
  auto bone = [&](const char* n) -> const Bone& {
    int i = sk.find(n);
    EXPECT_GE(i, 0) << n;
    return sk.bones[i];
  };
  expectNear(bone("root").tail, {0, 1, 0});
  // Chest has three children; the neck continues root->chest, so it is the tail.
  expectNear(bone("chest").tail, {0, 1.5, 0});
  expectNear(bone("armL").tail, {1, 1, 0});
  // Leaf with geometry along its parent's axis: the far end of its part.
  expectNear(bone("handL").tail, {1.2, 1, 0});
  // Leaf whose part lies off the parent's axis: toward the part (the arm runs -x).
  expectNear(bone("armR").tail, {-1, 1, 0});
  // Leaf with no geometry: half its parent's length along the parent's axis.
  EXPECT_EQ(bone("neck_end").partVertices, 0);
  EXPECT_TRUE(bone("neck_end").part.empty());
  expectNear(bone("neck_end").tail, {0, 1.8 + 0.15, 0});
  // armL points +x: the smallest rotation from +y turns x to -y and keeps z.
  expectNear(bone("armL").frame.col(1), {1, 0, 0}, 1e-9);
  expectNear(bone("armL").frame.col(0), {0, -1, 0}, 1e-9);
  expectNear(bone("armL").frame.col(2), {0, 0, 1}, 1e-9);
  for (const Bone& b : sk.bones) expectOrthonormalRightHanded(b);
  EXPECT_EQ(bone("handL").level, 3);
}

TEST(RigBuilder, ZeroLengthBoneTakesParentFrame) {
  ProcCharacter pc = testing::threeJointChain();
  // j1 -> j2 bends to +x; a duplicate joint at j2's head sits on top of it.
  pc.joints[2].local.translation = {1, 0, 0};
  pc.joints.push_back({"j2_dup", 2, Trs{{0, 0, 0}, {}, {1, 1, 1}}});
  pc.parts = {{{0, 0, 0}, {0, 1, 0}, 0.1, 0, 0}, {{0, 1, 0}, {1, 1, 0}, 0.1, 1, 0}};
  TempDir dir;
  Character ch = roundTrip(pc, dir);
  const Skeleton& sk = ch.skeleton;
  const Bone& j2 = sk.bones[sk.find("j2")];
  // j2's single child sits at its head: zero length, its parent's frame.
  EXPECT_NEAR(j2.length, 0, 1e-9);
  const Bone& j1 = sk.bones[sk.find("j1")];
  for (int c = 0; c < 3; ++c) expectNear(j2.frame.col(c), j1.frame.col(c), 1e-12);
  for (const Bone& b : sk.bones) expectOrthonormalRightHanded(b);
}

TEST(RigBuilder, RestHeightIsMeshYExtent) {
  TempDir dir;
  Character ch = roundTrip(testing::threeJointChain(), dir);
  EXPECT_NEAR(restHeight(ch.mesh), 2.6, 1e-5);
}

}  // namespace
}  // namespace charmix
