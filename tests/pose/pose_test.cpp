#include <gtest/gtest.h>

#include <cstdio>
#include <tiny_gltf.h>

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

using testing::foxToMan;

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
  std::unique_ptr<testing::SegmentedPair> pair = testing::makeChainAgainstSingleBone(true);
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

// The fox's chain _rootJoint, b_Root_00 (helpers, no part) and b_Hip_01 stands against
// CesiumMan's torso_joint_1; the run's root motion sits in b_Hip_01, the third bone. At
// t = 1 the helpers are slivers of torso_joint_1, so the bone must sit where the hip's
// piece sits: its head moved by the hip's translation and its axis along the piece.
TEST(Pose, RootMotionInALaterChainBoneMovesTheSingleBone) {
  auto& p = foxToMan();
  std::string u = unifiedAt(p, 1);
  UnifiedFile uf = readUnifiedJson(u);
  RigFile man = readRigJson(p.targetRig);
  const int pelvis = man.skeleton.find("Skeleton_torso_joint_1");
  int hipPiece = -1, pieces = 0;
  for (size_t i = 0; i < uf.skeleton.bones.size(); ++i) {
    const UnifiedBone& k = uf.skeleton.bones[i];
    if (k.target.bone != pelvis) continue;
    ++pieces;
    if (k.name == "b_Hip_01") hipPiece = static_cast<int>(i);
  }
  ASSERT_EQ(pieces, 3);  // _rootJoint, b_Root_00, b_Hip_01
  ASSERT_GE(hipPiece, 0);
  EXPECT_GT(uf.skeleton.bones[hipPiece].target.to - uf.skeleton.bones[hipPiece].target.from, 0.999);
  for (int frame : {5, 17}) {
    PoseSettings s;
    s.unifiedPath = u;
    s.clip = "source:Run";
    s.frame = frame;
    PoseFile pose = computePose(s);
    const Mat4& bone = pose.target.world[pelvis];
    const Mat4& piece = pose.unifiedSide.world[hipPiece];
    EXPECT_LE(length(bone.translation() - piece.translation()), 1e-4 * man.height) << frame;
    const Vec3 a = normalize(bone.linear() * Vec3{0, 1, 0}), b = normalize(piece.linear() * Vec3{0, 1, 0});
    EXPECT_GT(dot(a, b), std::cos(1e-3)) << frame;
  }
}

// An animator's clip made on the exported unified rig (paper Fig. 9) drives both sides.
TEST(Pose, ClipAnimatedOnTheExportedRigDrivesBothCharacters) {
  auto& p = foxToMan();
  TempDir d;
  UnifySettings us;
  us.correspondencePath = p.correspondence;
  us.t = 0.5;
  us.outputPath = d.file("unified.json");
  us.exportRig = d.file("rig.glb");
  UnifiedFile u = runUnify(us);
  // Animate the exported rig: bend the first constrained bone's node 30 degrees about x.
  tinygltf::Model m;
  tinygltf::TinyGLTF io;
  std::string err, warn;
  ASSERT_TRUE(io.LoadBinaryFromFile(&m, &err, &warn, us.exportRig)) << err;
  int k = -1;
  for (size_t i = 0; i < u.skeleton.bones.size() && k < 0; ++i)
    if (u.skeleton.bones[i].type == UnifiedType::Constrained && u.skeleton.bones[i].parent >= 0)
      k = static_cast<int>(i);
  ASSERT_GE(k, 0);
  int node = -1;
  for (size_t n = 0; n < m.nodes.size(); ++n)
    if (m.nodes[n].name == u.skeleton.bones[k].name) node = static_cast<int>(n);
  ASSERT_GE(node, 0);
  Quat rest{m.nodes[node].rotation[0], m.nodes[node].rotation[1], m.nodes[node].rotation[2],
            m.nodes[node].rotation[3]};
  Quat bend{std::sin(M_PI / 12), 0, 0, std::cos(M_PI / 12)};
  Quat posedQ = rest * bend;
  std::vector<float> times{0.f, 1.f};
  std::vector<float> values{float(rest.x), float(rest.y), float(rest.z), float(rest.w),
                            float(posedQ.x), float(posedQ.y), float(posedQ.z), float(posedQ.w)};
  auto addView = [&](const void* data, size_t bytes) {
    auto& buf = m.buffers[0].data;
    while (buf.size() % 4) buf.push_back(0);
    tinygltf::BufferView v;
    v.buffer = 0;
    v.byteOffset = buf.size();
    v.byteLength = bytes;
    buf.insert(buf.end(), static_cast<const unsigned char*>(data), static_cast<const unsigned char*>(data) + bytes);
    m.bufferViews.push_back(v);
    return static_cast<int>(m.bufferViews.size()) - 1;
  };
  tinygltf::Accessor in, out;
  in.bufferView = addView(times.data(), 8);
  in.count = 2;
  in.type = TINYGLTF_TYPE_SCALAR;
  in.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  in.minValues = {0};
  in.maxValues = {1};
  m.accessors.push_back(in);
  out.bufferView = addView(values.data(), 32);
  out.count = 2;
  out.type = TINYGLTF_TYPE_VEC4;
  out.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  m.accessors.push_back(out);
  tinygltf::Animation anim;
  anim.name = "Bend";
  tinygltf::AnimationSampler smp;
  smp.input = static_cast<int>(m.accessors.size()) - 2;
  smp.output = static_cast<int>(m.accessors.size()) - 1;
  smp.interpolation = "LINEAR";
  anim.samplers.push_back(smp);
  tinygltf::AnimationChannel ch;
  ch.sampler = 0;
  ch.target_node = node;
  ch.target_path = "rotation";
  anim.channels.push_back(ch);
  m.animations.push_back(anim);
  ASSERT_TRUE(io.WriteGltfSceneToFile(&m, d.file("anim.glb"), true, true, false, true));

  PoseSettings ps;
  ps.unifiedPath = us.outputPath;
  ps.clip = "rig:" + d.file("anim.glb") + ":Bend";
  ps.frame = 30;  // 1 s at 30 fps: the full bend
  ps.loop = false;
  PoseFile pose = computePose(ps);
  const UnifiedBone& ub = u.skeleton.bones[k];
  for (const Mat4* delta : {&pose.unifiedSide.deltas[k], &pose.source.deltas[ub.source.bone],
                            &pose.target.deltas[ub.target.bone]}) {
    Quat q = toQuat(delta->linear());
    // 30 degrees about some axis, the same on every side.
    EXPECT_NEAR(std::abs(q.w), std::cos(M_PI / 12), 1e-4);
  }
  for (size_t i = 0; i < u.skeleton.bones.size(); ++i)
    if (static_cast<int>(i) != k) {
      EXPECT_NEAR(std::abs(toQuat(pose.unifiedSide.deltas[i].linear()).w), 1.0, 1e-6);
    }
}

// At its own end (t = 0 for the source, 1 for the target) the unified skeleton posed by a
// character's clip is that character posed, bone by bone, in world space: every unified
// bone standing for a bone or a piece of one moves with it as glTF skinning moves a point
// fixed to that joint (J(time) J(rest)^-1, straight from the node graph). The pairs hold
// the pair kinds on both sides: chains against single bones split into pieces (fox ->
// CesiumMan's torso, the knight's spine), a root run absorbed into one bone (the fox's
// _rootJoint, b_Root_00, b_Hip_01), void bones, a forest of roots (the spider).
TEST(PoseTransfer, AtItsOwnEndTheUnifiedSkeletonIsTheCharacterPosed) {
  struct Case {
    const char* source;
    const char* target;
    const char* clip;
    int frame;
  };
  const Case cases[] = {
      {"fox/Fox.glb", "cesium_man/CesiumMan.glb", "source:Run", 7},
      {"fox/Fox.glb", "cesium_man/CesiumMan.glb", "target:#0", 20},
      {"quaternius_horse/Horse.gltf", "kaykit_mannequin_medium/Rig_Medium_MovementBasic.glb", "target:Running_A", 9},
      {"luanti_spider/gltf_spider_animated.gltf", "quaternius_horse/Horse.gltf", "source:ArmatureAction", 40},
      {"cesium_man/CesiumMan.glb", "quaternius_knight/KnightCharacter.gltf", "target:Run", 5},
  };
  for (const Case& c : cases) {
    std::unique_ptr<testing::SegmentedPair> p = testing::makeSegmentedPair(c.source, c.target);
    const bool fromSource = std::string(c.clip).rfind("source:", 0) == 0;
    // As a shot poses: on the unified skeleton at t = 0.5, the deltas sized for it.
    PoseSettings ps;
    ps.unifiedPath = unifiedAt(*p, 0.5);
    ps.clip = c.clip;
    ps.frame = c.frame;
    ps.keepRootMotion = true;
    const PoseFile pose = computePose(ps);
    UnifySettings us;
    us.correspondencePath = p->correspondence;
    us.t = fromSource ? 0 : 1;
    const UnifiedSkeleton U = makeUnified(us).skeleton;
    const RigFile srcRig = readRigJson(p->sourceRig), dstRig = readRigJson(p->targetRig);
    const RigFile& rig = fromSource ? srcRig : dstRig;
    const double hs = srcRig.height, hd = dstRig.height;
    const double ratio = (fromSource ? hs : hd) / (hs + (hd - hs) * pose.t);
    std::vector<Mat4> deltas = pose.unifiedSide.deltas;
    for (Mat4& m : deltas) m = scaledTranslation(m, ratio);
    const std::vector<Mat4> posedU = posedTransforms(asSkeleton(U), deltas);

    const Character ch = loadCharacter(rig.source.file);
    const std::string name = std::string(c.clip).substr(7);
    const Clip& clip = findCharacterClip(ch, name, rig.source.file);
    const std::vector<Mat4> now = boneWorldMatrices(ch, clip, pose.time);
    const std::vector<Mat4> rest = boneWorldMatrices(ch, Clip{}, 0);
    int checked = 0;
    double worst = 0;
    for (size_t k = 0; k < U.bones.size(); ++k) {
      const UnifiedBone& ub = U.bones[k];
      const BoneRef& r = fromSource ? ub.source : ub.target;
      if (r.empty()) continue;
      const Mat4 moves = now[r.bone] * inverseAffine(rest[r.bone]);
      worst = std::max({worst, length(posedU[k].translation() - transformPoint(moves, ub.head)),
                        length(transformPoint(posedU[k], Vec3{0, ub.length, 0}) - transformPoint(moves, ub.tail))});
      ++checked;
    }
    std::printf("[ own end ] %s -> %s %s frame %d: %d bones, worst %.2e of the height\n", c.source, c.target,
                c.clip, c.frame, checked, worst / rig.height);
    EXPECT_GT(checked, 4);
    EXPECT_LT(worst, 1e-5 * rig.height) << c.source << " -> " << c.target << " " << c.clip;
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
  // Not looped, a frame past the clip's end (the fox's Run is 1.16 s: 35 frames at 30 fps)
  // names the character's file and the clip.
  EXPECT_EQ(testing::runCommand(bin + " --clip source:Run --frame 36 --no-loop", nullptr, &err), 2);
  EXPECT_NE(err.find("Fox.glb"), std::string::npos) << err;
  EXPECT_NE(err.find("animations[2]"), std::string::npos) << err;
  EXPECT_FALSE(std::ifstream(d.file("p.json")).good());
  EXPECT_EQ(testing::runCommand(bin + " --clip source:Run --frame 34 --no-loop", nullptr, &err), 0) << err;
  std::remove(d.file("p.json").c_str());
  EXPECT_EQ(testing::runCommand(bin + " --clip source:Run --frame 3 --root-motion remove", nullptr, &err), 0) << err;
}

}  // namespace
}  // namespace charmix
