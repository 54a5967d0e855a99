// The segment stage on every shared character: counts, heights, facing and frames.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/rig_builder.h"
#include "io/ply.h"
#include "io/rig_json.h"
#include "segment/segment.h"
#include "testkit/temp_dir.h"

namespace charmix {
namespace {

struct Expected {
  const char* folder;
  const char* file;
  int joints;       // union of skin joints (MANIFEST.md)
  int vertices;     // POSITION counts
  double height;    // rest-pose Y extent a glTF viewer shows
  const char* head; // quadrupeds: a bone at the front, to check facing +Z
  const char* tail; //             and one at the back
};

const Expected kCharacters[] = {
    {"cesium_man", "CesiumMan.glb", 19, 3273, 1.51, nullptr, nullptr},
    {"fox", "Fox.glb", 24, 1728, 79.0, "b_Head_05", "b_Hip_01"},
    {"kaykit_animated_character", "KayKit_AnimatedCharacter_v1.2.glb", 6, 3652, 1.9, nullptr, nullptr},
    {"kaykit_knight", "Knight.glb", 23, 5328, 2.54, nullptr, nullptr},
    {"kaykit_mannequin_medium", "Rig_Medium_MovementBasic.glb", 23, 6675, 2.2, nullptr, nullptr},
    {"luanti_spider", "gltf_spider_animated.gltf", 57, 1000, 2.06, "Head", "Body.002"},
    {"quaternius_cow", "Cow.gltf", 28, 1644, 5.15, "Head", "Hips"},
    {"quaternius_horse", "Horse.gltf", 28, 1436, 6.91, "Head", "Hips"},
    {"quaternius_knight", "KnightCharacter.gltf", 31, 2058, 5.6, nullptr, nullptr},
    {"quaternius_llama", "Llama.gltf", 24, 1366, 5.85, "Head", "Hips"},
    {"robot_expressive", "RobotExpressive.glb", 43, 7214, 4.46, nullptr, nullptr},
};

void PrintTo(const Expected& e, std::ostream* os) { *os << e.folder; }

class RealCharacter : public ::testing::TestWithParam<Expected> {};

TEST_P(RealCharacter, SegmentsWithRightCountsHeightFacingAndFrames) {
  const Expected& e = GetParam();
  testing::TempDir out;
  SegmentSettings s;
  s.input = std::string(CHARMIX_TEST_DATA) + "/characters/" + e.folder + "/" + e.file;
  s.outputDir = out.path();
  s.previewSize = 128;
  SegmentResult r = runSegment(s);
  const Character& ch = r.character;
  const Skeleton& sk = ch.skeleton;

  EXPECT_EQ(sk.size(), e.joints);
  EXPECT_EQ(static_cast<int>(ch.mesh.positions.size()), e.vertices);
  // MANIFEST heights are rounded to 3 significant figures; the issue allows 1%.
  EXPECT_NEAR(restHeight(ch.mesh), e.height, 0.01 * e.height);

  // Every vertex labelled with a real bone; every bone with geometry has a box.
  for (int l : ch.mesh.labels) {
    ASSERT_GE(l, 0);
    ASSERT_LT(l, sk.size());
  }
  std::set<std::string> names;
  for (const Bone& b : sk.bones) {
    names.insert(b.name);
    Vec3 x = b.frame.col(0), y = b.frame.col(1), z = b.frame.col(2);
    EXPECT_NEAR(dot(x, x), 1, 1e-9) << b.name;
    EXPECT_NEAR(dot(y, y), 1, 1e-9) << b.name;
    EXPECT_NEAR(dot(z, z), 1, 1e-9) << b.name;
    EXPECT_NEAR(dot(x, y), 0, 1e-9) << b.name;
    EXPECT_NEAR(dot(x, z), 0, 1e-9) << b.name;
    EXPECT_NEAR(determinant(b.frame), 1, 1e-9) << b.name;
    if (b.length > 1e-6 * e.height) {
      Vec3 d = normalize(b.tail - b.head);
      EXPECT_NEAR(dot(d, y), 1, 1e-9) << b.name << ": y runs along the bone";
    }
    EXPECT_EQ(b.part.empty(), b.partVertices == 0) << b.name;
    if (b.parent >= 0) EXPECT_EQ(b.level, sk.bones[b.parent].level + 1);
  }
  EXPECT_EQ(static_cast<int>(names.size()), sk.size()) << "bone names are unique";

  if (e.head) {
    int h = sk.find(e.head), t = sk.find(e.tail);
    ASSERT_GE(h, 0);
    ASSERT_GE(t, 0);
    EXPECT_GT(sk.bones[h].head.z - sk.bones[t].head.z, 0.2 * e.height) << "faces +Z";
  }

  // The written files agree with the character.
  RigFile rig = readRigJson(r.rigPath);
  EXPECT_EQ(rig.skeleton.size(), sk.size());
  EXPECT_EQ(rig.labels, ch.mesh.labels);
  PlyMesh ply = readPly(rigMeshPath(r.rigPath, rig));
  EXPECT_EQ(ply.positions.size(), ch.mesh.positions.size());
  EXPECT_EQ(ply.triangles.size(), ch.mesh.triangles.size());
  EXPECT_EQ(ply.labels, ch.mesh.labels);
}

INSTANTIATE_TEST_SUITE_P(SharedAssets, RealCharacter, ::testing::ValuesIn(kCharacters),
                         [](const ::testing::TestParamInfo<Expected>& i) {
                           return std::string(i.param.folder);
                         });

TEST(RealCharacters, SpiderIsAForestWithNineRoots) {
  testing::TempDir out;
  SegmentSettings s;
  s.input = std::string(CHARMIX_TEST_DATA) + "/characters/luanti_spider/gltf_spider_animated.gltf";
  s.outputDir = out.path();
  s.preview = false;
  SegmentResult r = runSegment(s);
  EXPECT_EQ(r.character.skeleton.roots().size(), 9u);
}

TEST(RealCharacters, RobotRigidPartsAttachToJoints) {
  testing::TempDir out;
  SegmentSettings s;
  s.input = std::string(CHARMIX_TEST_DATA) + "/characters/robot_expressive/RobotExpressive.glb";
  s.outputDir = out.path();
  s.preview = false;
  SegmentResult r = runSegment(s);
  EXPECT_EQ(r.character.skins, 2);
  EXPECT_EQ(r.character.rigidMeshes, 12);
  const Skeleton& sk = r.character.skeleton;
  int head = sk.find("Head");
  ASSERT_GE(head, 0);
  EXPECT_GT(sk.bones[head].partVertices, 100);  // the rigid head mesh rides on the Head joint
}

}  // namespace
}  // namespace charmix
