#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cmath>
#include <filesystem>

#include "core/errors.h"
#include "io/character_reader.h"
#include "io/file_bytes.h"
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


// --- hostile files: each must be refused with the field named, before anything large is
// allocated or read.

const std::string kArm = std::string(CHARMIX_TEST_DATA) + "/../../fuzz/corpus/gltf/arm.gltf";

/// arm.gltf with `from` replaced by `to` (once; the text must contain it).
std::string armWith(const std::string& from, const std::string& to) {
  std::string s = testing::readText(kArm);
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

std::string refusal(const std::string& path, std::string* field = nullptr) {
  try {
    readGltfCharacter(path);
  } catch (const InputError& e) {
    if (field) *field = e.field();
    return e.what();
  }
  return "accepted";
}

TEST(GltfReader, AccessorCountsThatWouldWrapAreRefusedBeforeAllocating) {
  TempDir dir;
  struct Case {
    std::string from, to, field;
  };
  const std::vector<Case> cases = {
      // WEIGHTS_0 (accessor 3) and JOINTS_0 (2) with counts whose byte sizes wrap size_t.
      {R"("componentType":5126,"count":6,"type":"VEC4")",
       R"("componentType":5126,"count":4611686018427387904,"type":"VEC4")", "accessors[3].count"},
      {R"("componentType":5121,"count":6,"type":"VEC4")",
       R"("componentType":5121,"count":4611686018427387905,"type":"VEC4")", "accessors[2].count"},
      // POSITION with 3e8 elements: fits size_t, far past its 72-byte view.
      {R"("count":6,"type":"VEC3")", R"("count":300000000,"type":"VEC3")", "accessors[0]"},
      // byteOffset near 2^64: offset + size wraps to a small number.
      {R"("bufferView":0,"componentType":5126)",
       R"("bufferView":0,"byteOffset":18446744073709551600,"componentType":5126)", "accessors[0]"},
      {R"({"buffer":0,"byteOffset":0,"byteLength":72})",
       R"({"buffer":0,"byteOffset":18446744073709551600,"byteLength":72})", "bufferViews[0]"},
  };
  for (const Case& c : cases) {
    testing::writeText(dir.file("bad.gltf"), armWith(c.from, c.to));
    std::string field;
    const std::string what = refusal(dir.file("bad.gltf"), &field);
    EXPECT_EQ(field, c.field) << c.to << ": " << what;
  }
}

TEST(GltfReader, AZeroFilledAccessorLargerThanEveryBufferIsRefused) {
  TempDir dir;
  testing::writeText(dir.file("bad.gltf"),
                     armWith(R"({"bufferView":3,"componentType":5126,"count":6,"type":"VEC4"})",
                             R"({"componentType":5126,"count":1099511627776,"type":"VEC4"})"));
  std::string field;
  refusal(dir.file("bad.gltf"), &field);
  EXPECT_EQ(field, "accessors[3].count");
}

TEST(GltfReader, ANodeChainDeeperThanTheStackIsRead) {
  // 50,000 nested nodes above the arm: an iterative walk reads it, a recursive one overflows.
  const int depth = 50000;
  std::string s = testing::readText(kArm);
  std::string nodes;
  for (int i = 0; i < depth; ++i)
    nodes += R"({"name":"n)" + std::to_string(i) + R"(","children":[)" + std::to_string(i + 1) + "]},";
  const std::string oldNodes =
      R"([{"name":"arm","children":[1]},{"name":"j0","children":[2]},{"name":"j1","translation":[0,1,0]},{"name":"mesh","mesh":0,"skin":0}])";
  const std::string d = std::to_string(depth);
  const std::string newNodes = "[" + nodes + R"({"name":"arm","children":[)" +
                               std::to_string(depth + 1) + R"(]},{"name":"j0","children":[)" +
                               std::to_string(depth + 2) +
                               R"(]},{"name":"j1","translation":[0,1,0]},{"name":"mesh","mesh":0,"skin":0}])";
  ASSERT_NE(s.find(oldNodes), std::string::npos);
  s.replace(s.find(oldNodes), oldNodes.size(), newNodes);
  s.replace(s.find(R"("nodes":[0,3])"), 13, R"("nodes":[0,)" + std::to_string(depth + 3) + "]");
  s.replace(s.find(R"("joints":[1,2])"), 14,
            R"("joints":[)" + std::to_string(depth + 1) + "," + std::to_string(depth + 2) + "]");
  TempDir dir;
  testing::writeText(dir.file("deep.gltf"), s);
  Character ch = readGltfCharacter(dir.file("deep.gltf"));
  ASSERT_EQ(ch.skeleton.size(), 2);
  EXPECT_EQ(ch.skeleton.bones[0].name, "j0");
  EXPECT_EQ(ch.skeleton.bones[1].parent, 0);
  EXPECT_NEAR(ch.skeleton.bones[1].head.y, 1.0, 1e-9);
}

/// arm.gltf with its buffer moved to a side file named by `uri`.
std::string armWithBufferUri(const std::string& uri) {
  std::string s = testing::readText(kArm);
  const size_t at = s.find(R"("uri":"data:)");
  const size_t end = s.find('"', at + 7);
  s.replace(at, end + 1 - at, R"("uri":")" + uri + "\"");
  return s;
}

TEST(GltfReader, BufferUrisMustNameRegularFilesInsideTheModelsFolder) {
  TempDir dir;
  std::filesystem::create_directories(dir.file("model"));
  testing::writeText(dir.file("outside.bin"), std::string(344, '\0'));
  ASSERT_EQ(::mkfifo(dir.file("model/fifo.bin").c_str(), 0600), 0);
  for (const std::string uri : {"../outside.bin", "fifo.bin", "/dev/zero"}) {
    testing::writeText(dir.file("model/bad.gltf"), armWithBufferUri(uri));
    std::string field;
    const std::string what = refusal(dir.file("model/bad.gltf"), &field);
    EXPECT_NE(what, "accepted") << uri;
    EXPECT_TRUE(field == "buffers" || field.empty()) << uri << ": " << field << " " << what;
  }
}

TEST(FileView, RefusesDevicesAndFifos) {
  TempDir dir;
  ASSERT_EQ(::mkfifo(dir.file("fifo").c_str(), 0600), 0);
  for (const std::string& path : {std::string("/dev/zero"), dir.file("fifo")})
    EXPECT_THROW(readFileBytes(path), InputError) << path;
}

}  // namespace
}  // namespace charmix
