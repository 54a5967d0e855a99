#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <memory>

#include "core/clip_sampler.h"
#include "core/pose.h"
#include "io/character_reader.h"
#include "io/correspondence_json.h"
#include "io/rig_json.h"
#include "io/unified_json.h"
#include "pose/pose_stage.h"
#include "segment/segment.h"
#include "testkit/pair_fixture.h"
#include "testkit/procedural_gltf.h"
#include "testkit/temp_dir.h"
#include "unify/unify.h"

namespace charmix {
namespace {

using testing::TempDir;

testing::SegmentedPair& foxToMan() {
  static auto* p = testing::makeSegmentedPair("fox/Fox.glb", "cesium_man/CesiumMan.glb");
  return *p;
}

std::string unifiedAt(testing::SegmentedPair& p, double t) {
  std::string path = p.dir.file("unified_" + std::to_string(t) + ".json");
  UnifySettings s;
  s.correspondencePath = p.correspondence;
  s.t = t;
  s.outputPath = path;
  s.force = true;
  runUnify(s);
  return path;
}

/// glTF skinning straight from the clip: v = sum w J(t) J_rest^-1 (rest of influence).
std::vector<Vec3> directSkin(const Character& ch, const Clip& clip, double time) {
  std::vector<Mat4> posed = boneWorldMatrices(ch, clip, time);
  std::vector<Mat4> rest = boneWorldMatrices(ch, Clip{}, 0);
  std::vector<Vec3> out;
  for (const SkinInfluences& inf : ch.mesh.influences) {
    Vec3 p{};
    for (int k = 0; k < kMaxInfluences && inf.bone[k] >= 0; ++k)
      p += transformPoint(posed[inf.bone[k]] * inverseAffine(rest[inf.bone[k]]), inf.rest[k]) * inf.weight[k];
    out.push_back(p);
  }
  return out;
}

double maxError(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double m = 0;
  for (size_t i = 0; i < a.size(); ++i) m = std::max(m, length(a[i] - b[i]));
  return m;
}

const Clip& clipNamed(const Character& ch, const std::string& name) {
  for (const Clip& c : ch.clips)
    if (c.name == name) return c;
  return ch.clips.at(0);
}

TEST(Pose, FoxRunRoundTripsThroughTheUnifiedRigAtZero) {
  auto& p = foxToMan();
  std::string u = unifiedAt(p, 0);
  Character fox = loadCharacter(readRigJson(p.sourceRig).source.file);
  const Clip& run = clipNamed(fox, "Run");
  double h = readRigJson(p.sourceRig).height;
  for (int frame : {0, 7, 13, 29}) {
    PoseSettings s;
    s.unifiedPath = u;
    s.clip = "source:Run";
    s.frame = frame;
    PoseFile pose = computePose(s);
    std::vector<Vec3> ours = skinMesh(fox, pose.source.world);
    std::vector<Vec3> direct = directSkin(fox, run, pose.time);
    double err = maxError(ours, direct);
    EXPECT_LE(err, 1e-4 * h) << "frame " << frame;
    // The clip really moves the fox (the test would pass on a rest pose otherwise).
    EXPECT_GT(maxError(direct, fox.mesh.positions), 0.02 * h) << "frame " << frame;
  }
}

TEST(Pose, CesiumWalkRoundTripsAtOne) {
  auto& p = foxToMan();
  std::string u = unifiedAt(p, 1);
  Character man = loadCharacter(readRigJson(p.targetRig).source.file);
  double h = readRigJson(p.targetRig).height;
  for (int frame : {0, 11, 40}) {
    PoseSettings s;
    s.unifiedPath = u;
    s.clip = "target:#0";  // CesiumMan's walk has no name
    s.frame = frame;
    PoseFile pose = computePose(s);
    double err = maxError(skinMesh(man, pose.target.world), directSkin(man, man.clips[0], pose.time));
    EXPECT_LE(err, 1e-4 * h) << "frame " << frame;
  }
}

TEST(Pose, ConstrainedBonesShareTheirRotationAndRestIsIdentity) {
  auto& p = foxToMan();
  std::string u = unifiedAt(p, 0.5);
  PoseSettings s;
  s.unifiedPath = u;
  s.clip = "source:Walk";
  s.frame = 5;
  PoseFile pose = computePose(s);
  UnifiedFile uf = readUnifiedJson(u);
  int checked = 0;
  for (size_t i = 0; i < uf.skeleton.bones.size(); ++i) {
    const UnifiedBone& k = uf.skeleton.bones[i];
    if (k.type != UnifiedType::Constrained) continue;
    Mat3 rs = pose.source.deltas[k.source.bone].linear(), rd = pose.target.deltas[k.target.bone].linear();
    Quat qs = toQuat(rs), qd = toQuat(rd);
    EXPECT_NEAR(std::abs(qs.x * qd.x + qs.y * qd.y + qs.z * qd.z + qs.w * qd.w), 1.0, 1e-9) << k.name;
    ++checked;
  }
  EXPECT_GT(checked, 10);
  s.clip = "";
  PoseFile rest = computePose(s);
  RigFile src = readRigJson(p.sourceRig);
  std::vector<Mat4> restT = restTransforms(src.skeleton);
  for (size_t b = 0; b < restT.size(); ++b)
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) EXPECT_NEAR(rest.source.world[b].m[c][r], restT[b].m[c][r], 1e-9);
}

TEST(Pose, SingleBoneOfALoosePairKeepsItsOwnClipExactly) {
  // two (a, b) drives a unified rig whose b is split against a three-bone chain.
  std::unique_ptr<testing::SegmentedPair> pair(testing::makeChainAgainstSingleBone(true));
  const TempDir& d = pair->dir;
  for (double t : {0.0, 0.5, 1.0}) {
    UnifySettings us;
    us.correspondencePath = pair->correspondence;
    us.t = t;
    us.outputPath = d.file("u.json");
    us.force = true;
    runUnify(us);
    PoseSettings ps;
    ps.unifiedPath = d.file("u.json");
    ps.clip = "target:Clip0";
    ps.frame = 15;  // 0.5 s at 30 fps
    PoseFile pose = computePose(ps);
    Character ch = loadCharacter(d.file("two.gltf"));
    std::vector<Mat4> expect = clipDeltas(ch, ch.clips[0], 0.5);
    for (int b = 0; b < 2; ++b)
      for (int col = 0; col < 4; ++col)
        for (int r = 0; r < 4; ++r)
          EXPECT_NEAR(pose.target.deltas[b].m[col][r], expect[b].m[col][r], 1e-9) << "t " << t << " bone " << b;
    // The chain's first bone carries b's bend, the second none.
    Quat q1 = toQuat(pose.source.deltas[1].linear()), q2 = toQuat(pose.source.deltas[2].linear());
    EXPECT_NEAR(std::abs(q1.x), std::sin(M_PI / 16), 1e-6);
    EXPECT_NEAR(std::abs(q2.w), 1, 1e-9);
  }
}

TEST(PoseBadInput, MissingClipAndBadSpecExitTwo) {
  auto& p = foxToMan();
  std::string u = unifiedAt(p, 0.5);
  TempDir d;
  const std::string bin = std::string(CHARMIX_BIN_DIR) + "/charmix-pose " + u + " -o " + d.file("p.json");
  std::string err;
  EXPECT_EQ(testing::runCommand(bin + " --clip source:Dance", nullptr, &err), 2);
  EXPECT_NE(err.find("no clip 'Dance'"), std::string::npos) << err;
  EXPECT_EQ(testing::runCommand(bin + " --clip elsewhere:Run", nullptr, &err), 2);
  EXPECT_EQ(testing::runCommand(bin + " --clip source:Run --fps 0", nullptr, &err), 2);
  EXPECT_EQ(testing::runCommand(bin + " --clip source:Run --root-motion drop", nullptr, &err), 2);
  EXPECT_FALSE(std::ifstream(d.file("p.json")).good());
  EXPECT_EQ(testing::runCommand(bin + " --clip source:Run --frame 3 --root-motion remove", nullptr, &err), 0) << err;
}

}  // namespace
}  // namespace charmix
