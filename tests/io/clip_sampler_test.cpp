#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "core/clip_sampler.h"
#include "core/errors.h"
#include "io/character_reader.h"
#include "testkit/procedural_gltf.h"
#include "testkit/temp_dir.h"

namespace charmix {
namespace {

using testing::TempDir;

Character animatedChain(TempDir& dir) {
  testing::ProcCharacter pc = testing::threeJointChain();
  double s = std::sin(M_PI / 4), c = std::cos(M_PI / 4);
  pc.channels = {
      {1, "rotation", "LINEAR", {{0.f, {0, 0, 0, 1}}, {1.f, {0, float(s), 0, float(c)}}}},
      {2, "translation", "STEP", {{0.f, {0, 1, 0}}, {0.5f, {0, 3, 0}}}},
      // CUBICSPLINE: (in-tangent, value, out-tangent) per key.
      {0, "scale", "CUBICSPLINE",
       {{0.f, {0, 0, 0, 1, 1, 1, 0, 0, 0}}, {2.f, {0, 0, 0, 3, 3, 3, 0, 0, 0}}}}};
  testing::writeProceduralGltf(pc, dir.file("anim.gltf"));
  return loadCharacter(dir.file("anim.gltf"));
}

TEST(ClipSampler, ClipTimeLoopsHoldsAPoseClipAndRefusesFramesPastAnUnloopedEnd) {
  Clip walk;
  walk.name = "Walk";
  walk.index = 2;
  walk.start = 0.5;
  walk.duration = 2;
  EXPECT_DOUBLE_EQ(characterClipTime(walk, 72, 24, true, "w.glb"), 0.5 + 1);  // 3 s wraps to 1
  EXPECT_DOUBLE_EQ(characterClipTime(walk, 48, 24, false, "w.glb"), 0.5 + 2);  // the last key
  try {
    characterClipTime(walk, 49, 24, false, "w.glb");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("animations[2]"), std::string::npos) << e.what();
  }
  // A clip of one key (a T-pose) has no length: looped, every frame is that pose.
  Clip pose;
  pose.start = 0;
  pose.duration = 0;
  EXPECT_DOUBLE_EQ(characterClipTime(pose, 30, 30, true, "p.glb"), 0);
  EXPECT_THROW(characterClipTime(pose, 30, 30, false, "p.glb"), InputError);
}

TEST(ClipSampler, ProceduralKeysLinearStepAndCubic) {
  TempDir dir;
  Character ch = animatedChain(dir);
  ASSERT_EQ(ch.clips.size(), 1u);
  const Clip& clip = ch.clips[0];
  EXPECT_DOUBLE_EQ(clip.duration, 2.0);
  int n1 = ch.skeleton.bones[1].node, n2 = ch.skeleton.bones[2].node, n0 = ch.skeleton.bones[0].node;
  std::vector<Trs> at1 = sampleClip(ch, clip, 1.0);
  EXPECT_NEAR(at1[n1].rotation.y, std::sin(M_PI / 4), 1e-6);  // the key itself
  std::vector<Trs> half = sampleClip(ch, clip, 0.5);
  EXPECT_NEAR(half[n1].rotation.y, std::sin(M_PI / 8), 1e-6);  // slerp halfway
  EXPECT_NEAR(half[n2].translation.y, 3, 1e-6);                 // STEP at its key
  std::vector<Trs> before = sampleClip(ch, clip, 0.49);
  EXPECT_NEAR(before[n2].translation.y, 1, 1e-6);  // STEP holds the previous key
  // Hermite with zero tangents: smoothstep, so the midpoint is the mean.
  std::vector<Trs> mid = sampleClip(ch, clip, 1.0);
  EXPECT_NEAR(mid[n0].scale.x, 2, 1e-6);
  std::vector<Trs> q = sampleClip(ch, clip, 0.5);
  EXPECT_NEAR(q[n0].scale.x, 1 + 2 * (3 * 0.0625 - 2 * 0.015625), 1e-6);
  // Past the end: clamped to the last key.
  EXPECT_NEAR(sampleClip(ch, clip, 5.0)[n0].scale.x, 3, 1e-6);
}

TEST(ClipSampler, BoneLocalMatricesComposeToWorld) {
  TempDir dir;
  Character ch = animatedChain(dir);
  std::vector<Mat4> world = boneWorldMatrices(ch, ch.clips[0], 0.7);
  std::vector<Mat4> local = boneLocalMatrices(ch, ch.clips[0], 0.7);
  Mat4 composed = world[1] * local[2];
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) EXPECT_NEAR(composed.m[c][r], world[2].m[c][r], 1e-9);
}

// On every shared character: each channel sampled at each of its key times gives that key.
TEST(ClipSampler, RealClipsReproduceKeyframesAtKeyTimes) {
  namespace fs = std::filesystem;
  int checked = 0;
  for (const auto& dirEntry : fs::directory_iterator(std::string(CHARMIX_TEST_DATA) + "/characters")) {
    if (!dirEntry.is_directory()) continue;
    for (const auto& f : fs::directory_iterator(dirEntry.path())) {
      std::string ext = f.path().extension().string();
      if (ext != ".glb" && ext != ".gltf") continue;
      Character ch = loadCharacter(f.path().string());
      for (const Clip& clip : ch.clips) {
        for (const Channel& c : clip.channels) {
          int n = c.path == ChannelPath::Rotation ? 4 : 3;
          int stride = c.interpolation == Interpolation::CubicSpline ? 3 * n : n;
          int off = c.interpolation == Interpolation::CubicSpline ? n : 0;
          size_t step = std::max<size_t>(1, c.times.size() / 5);
          for (size_t k = 0; k < c.times.size(); k += step) {
            if ((k > 0 && c.times[k - 1] == c.times[k]) ||
                (k + 1 < c.times.size() && c.times[k + 1] == c.times[k]))
              continue;  // a repeated time is a jump: either side is right
            Trs t = sampleClip(ch, clip, c.times[k])[c.node];
            const float* v = &c.values[k * stride + off];
            if (c.path == ChannelPath::Rotation) {
              Quat key = normalize(Quat{v[0], v[1], v[2], v[3]});
              double d = std::abs(key.x * t.rotation.x + key.y * t.rotation.y +
                                  key.z * t.rotation.z + key.w * t.rotation.w);
              EXPECT_NEAR(d, 1.0, 1e-5) << f.path() << " " << clip.name;
            } else {
              Vec3 got = c.path == ChannelPath::Translation ? t.translation : t.scale;
              for (int i = 0; i < 3; ++i)
                EXPECT_NEAR(got[i], v[i], 1e-5 * (1 + std::abs(v[i]))) << f.path() << " " << clip.name;
            }
            ++checked;
          }
        }
      }
    }
  }
  EXPECT_GT(checked, 1000);
}

}  // namespace
}  // namespace charmix
