#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.h"
#include "io/character_reader.h"
#include "io/gltf_reader.h"
#include "testkit/procedural_gltf.h"
#include "testkit/temp_dir.h"

namespace charmix {
namespace {

using testing::ProcCharacter;
using testing::TempDir;

void expectNear(Vec3 a, Vec3 b, double tol = 1e-5) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

Quat axisAngle(Vec3 axis, double angle) {
  Vec3 a = normalize(axis) * std::sin(angle / 2);
  return {a.x, a.y, a.z, std::cos(angle / 2)};
}

TEST(GltfReader, ZUpRootAndMeshSpaceGiveYUpWorldRest) {
  // A CesiumMan-like file: a non-joint root rotates a Z-up rig into Y-up, and the skinned
  // mesh is stored in Z-up space with inverse-bind matrices to match.
  ProcCharacter pc;
  Quat zUpToYUp = axisAngle({1, 0, 0}, -M_PI / 2);  // (0,0,1) -> (0,1,0)
  pc.rootNode.rotation = zUpToYUp;
  pc.meshSpace = toMat4(Trs{{}, zUpToYUp, {1, 1, 1}});
  pc.joints = {{"hips", -1, Trs{{0, 0, 1}, {}, {1, 1, 1}}},    // z-up offsets
               {"spine", 0, Trs{{0, 0, 0.5}, {}, {1, 1, 1}}}};
  pc.parts = {{{0, 1, 0}, {0, 1.5, 0}, 0.1, 0, 0}, {{0, 1.5, 0}, {0, 2, 0}, 0.1, 1, 0}};
  TempDir dir;
  testing::writeProceduralGltf(pc, dir.file("z.gltf"));
  Character ch = loadCharacter(dir.file("z.gltf"));
  ASSERT_EQ(ch.skeleton.size(), 2);
  expectNear(ch.skeleton.bones[0].head, {0, 1, 0});
  expectNear(ch.skeleton.bones[1].head, {0, 1.5, 0});
  double ymin = 1e9, ymax = -1e9;
  for (Vec3 p : ch.mesh.positions) ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y);
  EXPECT_NEAR(ymin, 1.0, 1e-5);
  EXPECT_NEAR(ymax, 2.0, 1e-5);
}

TEST(GltfReader, MatrixNodesAndNonUnitScale) {
  ProcCharacter pc = testing::threeJointChain();
  pc.joints[0].local.scale = {2, 2, 2};  // everything below doubles
  pc.joints[1].writeAsMatrix = true;
  // With j0 scaled by 2, j1 sits at y=2 and j2 at y=4; parts must match those heads.
  pc.parts = {{{0, 0, 0}, {0, 2, 0}, 0.1, 0, 0}, {{0, 2, 0}, {0, 4, 0}, 0.1, 1, 0}};
  TempDir dir;
  testing::writeProceduralGltf(pc, dir.file("s.gltf"));
  Character ch = loadCharacter(dir.file("s.gltf"));
  expectNear(ch.skeleton.bones[1].head, {0, 2, 0});
  expectNear(ch.skeleton.bones[2].head, {0, 4, 0});
  EXPECT_TRUE(ch.nodes[ch.skeleton.bones[1].node].hasMatrix);
}

TEST(GltfReader, MergesSkinsAndAttachesRigidParts) {
  ProcCharacter pc = testing::threeJointChain();
  pc.skins = 2;
  pc.parts[1].skin = 1;   // second skin over the same joints
  pc.parts[2].skin = -1;  // rigid mesh parented to j2
  TempDir dir;
  testing::writeProceduralGltf(pc, dir.file("m.gltf"));
  Character ch = loadCharacter(dir.file("m.gltf"));
  EXPECT_EQ(ch.skeleton.size(), 3);  // union of both skins' joints
  EXPECT_EQ(ch.skins, 2);
  EXPECT_EQ(ch.rigidMeshes, 1);
  ASSERT_EQ(ch.mesh.positions.size(), 24u);
  for (int v = 16; v < 24; ++v) {
    EXPECT_EQ(ch.mesh.labels[v], 2);
    EXPECT_GE(ch.mesh.positions[v].y, 2 - 1e-5);  // rigid part placed at j2 in world
  }
}

TEST(GltfReader, MissingAndDuplicateNamesBecomeUnique) {
  ProcCharacter pc = testing::threeJointChain();
  pc.joints[0].name = "";
  pc.joints[1].name = "bone";
  pc.joints[2].name = "bone";
  TempDir dir;
  testing::writeProceduralGltf(pc, dir.file("n.gltf"));
  Character ch = loadCharacter(dir.file("n.gltf"));
  EXPECT_EQ(ch.skeleton.bones[0].name, "node_1");  // glTF node index 1
  EXPECT_EQ(ch.skeleton.bones[1].name, "bone");
  EXPECT_EQ(ch.skeleton.bones[2].name, "bone#2");
}

TEST(GltfReader, WeightsAreRenormalised) {
  ProcCharacter pc = testing::threeJointChain();
  TempDir dir;
  testing::writeProceduralGltf(pc, dir.file("w.gltf"));
  Character ch = loadCharacter(dir.file("w.gltf"));
  for (const SkinInfluences& inf : ch.mesh.influences) {
    double s = 0;
    for (float w : inf.weight) s += w;
    EXPECT_NEAR(s, 1.0, 1e-6);
  }
}

TEST(GltfReader, RejectsFileWithoutSkin) {
  TempDir dir;
  testing::writeText(dir.file("plain.gltf"),
                     R"({"asset":{"version":"2.0"},"nodes":[{"name":"a"}],"scenes":[{"nodes":[0]}]})");
  try {
    readGltfCharacter(dir.file("plain.gltf"));
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "skins");
  }
}

}  // namespace
}  // namespace charmix
