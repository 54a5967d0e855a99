#include <gtest/gtest.h>

#include "core/errors.h"
#include "io/character_reader.h"
#include "io/rig_json.h"
#include "testkit/procedural_gltf.h"
#include "testkit/temp_dir.h"

namespace charmix {
namespace {

using testing::TempDir;

TEST(RigJson, RoundTripKeepsBonesLabelsAndClips) {
  TempDir dir;
  testing::writeProceduralGltf(testing::branchingBiped(), dir.file("b.gltf"));
  Character ch = loadCharacter(dir.file("b.gltf"));
  RigFile out = makeRigFile(ch, "rest.ply");
  writeRigJson(dir.file("rig.json"), out);
  RigFile in = readRigJson(dir.file("rig.json"));
  ASSERT_EQ(in.skeleton.size(), ch.skeleton.size());
  for (int i = 0; i < in.skeleton.size(); ++i) {
    const Bone& a = ch.skeleton.bones[i];
    const Bone& b = in.skeleton.bones[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.parent, b.parent);
    EXPECT_EQ(a.children, b.children);
    EXPECT_EQ(a.level, b.level);
    EXPECT_DOUBLE_EQ(a.tail.x, b.tail.x);
    EXPECT_DOUBLE_EQ(a.frame.m[0][1], b.frame.m[0][1]);
    EXPECT_EQ(a.part.empty(), b.part.empty());
    if (!a.part.empty()) {
      EXPECT_DOUBLE_EQ(a.part.max.y, b.part.max.y);
    }
  }
  EXPECT_EQ(in.labels, ch.mesh.labels);
  EXPECT_EQ(in.source.sha256, ch.source.sha256);
  EXPECT_EQ(in.source.sha256.size(), 64u);
  EXPECT_NEAR(in.height, out.height, 1e-12);
}

TEST(RigJson, ErrorsNameTheKeyPath) {
  TempDir dir;
  testing::writeProceduralGltf(testing::threeJointChain(), dir.file("c.gltf"));
  writeRigJson(dir.file("rig.json"), makeRigFile(loadCharacter(dir.file("c.gltf")), "rest.ply"));
  std::string text = testing::readText(dir.file("rig.json"));
  auto corrupt = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    t.replace(at, from.size(), to);
    testing::writeText(dir.file("bad.json"), t);
    try {
      readRigJson(dir.file("bad.json"));
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string("no error");
  };
  EXPECT_EQ(corrupt("\"level\": 1", "\"level\": \"one\""), "bones[1].level");
  EXPECT_EQ(corrupt("\"parent\": \"j0\"", "\"parent\": \"nobody\""), "bones[1].parent");
  EXPECT_EQ(corrupt("\"format\": \"charmix.rig/1\"", "\"format\": \"charmix.rig/9\""), "format");
  EXPECT_EQ(corrupt("\"labels\": [0", "\"labels\": [7"), "labels[0]");
}

}  // namespace
}  // namespace charmix
