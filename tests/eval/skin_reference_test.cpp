// The reference that does not go through the unified rig (charmix-eval --skin): plain glTF
// linear blend skinning checked against an analytic rotation, against the pose stack's own
// skinning, and against Blender's armature deformation; the distance figures it is
// compared with (p90, p99, share beyond 3 voxels, pocket area share) on closed-form shapes.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "core/pose.h"
#include "eval/skinned_reference.h"
#include "eval/surface_distance.h"
#include "eval/surface_measures.h"
#include "io/character_reader.h"
#include "io/ply.h"
#include "testkit/procedural_gltf.h"
#include "testkit/procedural_mesh.h"
#include "testkit/temp_dir.h"

namespace charmix {
namespace {

const std::string kEval = std::string(CHARMIX_BIN_DIR) + "/charmix-eval";
const float kS = static_cast<float>(std::sqrt(0.5));

/// The three-joint chain with j1 (head at y = 1) turning 90° about +Z over the first
/// second and holding it for another; j1's child j2 rides along.
testing::ProcCharacter bentChain() {
  testing::ProcCharacter c = testing::threeJointChain();
  c.channels.push_back({1, "rotation", "LINEAR",
                        {{0.f, {0, 0, 0, 1}}, {1.f, {0, 0, kS, kS}}, {2.f, {0, 0, kS, kS}}}});
  return c;
}

/// Where vertex `p` of bone `bone` should go when j1 turns by `angle` about +Z through its
/// head (0, 1, 0).
Vec3 expected(Vec3 p, const std::string& bone, double angle) {
  if (bone == "j0") return p;
  const double c = std::cos(angle), s = std::sin(angle);
  const Vec3 q = p - Vec3{0, 1, 0};
  return Vec3{c * q.x - s * q.y, s * q.x + c * q.y, q.z} + Vec3{0, 1, 0};
}

double maxDeviation(const Character& ch, const std::vector<Vec3>& skinned, double angle) {
  double worst = 0;
  for (size_t v = 0; v < skinned.size(); ++v) {
    const std::string& bone = ch.skeleton.bones[ch.mesh.influences[v].bone[0]].name;
    worst = std::max(worst, length(skinned[v] - expected(ch.mesh.positions[v], bone, angle)));
  }
  return worst;
}

TEST(SkinReference, OneBoneTurnedNinetyDegreesMatchesTheRotation) {
  testing::TempDir dir;
  const std::string file = dir.file("chain.gltf");
  testing::writeProceduralGltf(bentChain(), file);
  SkinReferenceSettings s;
  s.character = file;
  s.clip = "Clip0";
  s.frame = 24;
  s.fps = 24;
  SkinnedReference r = skinReference(s);
  EXPECT_EQ(r.clip, "Clip0");
  EXPECT_DOUBLE_EQ(r.time, 1.0);
  Character ch = loadCharacter(file);
  ASSERT_EQ(r.surface.positions.size(), ch.mesh.positions.size());
  const double dev = maxDeviation(ch, r.surface.positions, M_PI / 2);
  std::printf("  90 degrees: max deviation from the analytic rotation %.3g\n", dev);
  EXPECT_LT(dev, 1e-6);
  // Something really moved: j2's tip (y = 2.6 at rest) swings out to x <= -1.6.
  double minX = 0;
  for (const Vec3& p : r.surface.positions) minX = std::min(minX, p.x);
  EXPECT_LT(minX, -1.6 + 1e-6);

  // Half way (frame 12): slerp's exact 45°; the clip by index too.
  s.frame = 12;
  s.clip = "#0";
  EXPECT_LT(maxDeviation(ch, skinReference(s).surface.positions, M_PI / 4), 1e-6);
  // Looping as charmix-pose: frame 72 at 24 fps wraps the 2 s clip to 1 s. Not looped,
  // the clip's last frame is its end and a frame past it is refused, naming the clip.
  s.frame = 72;
  EXPECT_DOUBLE_EQ(skinReference(s).time, 1.0);
  s.loop = false;
  s.frame = 48;
  EXPECT_DOUBLE_EQ(skinReference(s).time, 2.0);
  s.frame = 49;
  try {
    skinReference(s);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("animations[0]"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("past the end"), std::string::npos) << e.what();
  }
  s.frame = 72;
  // The rest pose: no clip.
  s.clip = "";
  SkinnedReference rest = skinReference(s);
  EXPECT_EQ(rest.clip, "rest");
  EXPECT_LT(maxDeviation(ch, rest.surface.positions, 0), 1e-9);
  // A clip it lacks names the file and lists what it has.
  s.clip = "Run";
  try {
    skinReference(s);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("Clip0"), std::string::npos) << e.what();
  }
}

TEST(SkinReference, AgreesWithThePoseStacksSkinningAndRemovesRootTravel) {
  testing::TempDir dir;
  const std::string file = dir.file("chain.gltf");
  testing::ProcCharacter c = bentChain();
  c.channels.push_back({0, "translation", "LINEAR",
                        {{0.f, {0, 0, 0}}, {2.f, {2, 0.5f, -4}}}});
  testing::writeProceduralGltf(c, file);
  Character ch = loadCharacter(file);
  const Clip& clip = findCharacterClip(ch, "Clip0", file);
  const double time = 0.7;
  std::vector<Vec3> ours = skinCharacter(ch, &clip, time);
  std::vector<Vec3> stack = skinMesh(ch, posedTransforms(ch.skeleton, clipDeltas(ch, clip, time)));
  ASSERT_EQ(ours.size(), stack.size());
  double worst = 0;
  for (size_t v = 0; v < ours.size(); ++v) worst = std::max(worst, length(ours[v] - stack[v]));
  EXPECT_LT(worst, 1e-9);
  // Without root motion only the vertical travel (0.5 · 0.35) is left.
  std::vector<Vec3> kept = skinCharacter(ch, &clip, time, /*keepRootMotion=*/false);
  for (size_t v = 0; v < ours.size(); ++v) {
    const Vec3 d = ours[v] - kept[v];
    EXPECT_NEAR(d.x, 2 * 0.35, 1e-6);
    EXPECT_NEAR(d.y, 0, 1e-9);
    EXPECT_NEAR(d.z, -4 * 0.35, 1e-6);
  }
}

/// A square of `n`×`n` cells over [x0, x1]×[y0, y1] in the plane z = k·x.
EvalSurface tiltedSquare(double x0, double x1, double y0, double y1, double k, int n = 8) {
  EvalSurface s;
  s.file = "square";
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double x = x0 + (x1 - x0) * i / n, y = y0 + (y1 - y0) * j / n;
      s.positions.push_back({x, y, k * x});
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i;
      s.triangles.push_back({a, a + 1, a + n + 2});
      s.triangles.push_back({a, a + n + 2, a + n + 1});
    }
  return s;
}

// The unit square at z = 0 against the plane z = k x: a point (x, y, 0) lies k x / √(1+k²)
// from the plane, so with x uniform the distances are uniform on [0, D], D = k / √(1+k²):
// the q-quantile is q D and the share beyond d is 1 - d / D.
TEST(SurfaceDistance, QuantilesAndShareBeyondMatchAUniformSpread) {
  const double k = 0.2, D = k / std::sqrt(1 + k * k);
  EvalSurface a = tiltedSquare(0, 1, 0, 1, 0), b = tiltedSquare(-1, 2, -1, 2, k);
  const double voxel = 0.1 / 3;  // 3 voxels = 0.1
  const int n = 40000;
  DistanceStats d = pointDistances(sampleSurface(a, n, 7), b, 3 * voxel);
  std::printf("  D %.5f: p90 %.5f (exact %.5f), p99 %.5f (%.5f), share beyond %.5f (%.5f)\n", D,
              d.p90, 0.9 * D, d.p99, 0.99 * D, d.farShare, 1 - 0.1 / D);
  EXPECT_EQ(d.samples, n);
  EXPECT_NEAR(d.p90, 0.90 * D, 0.01 * D);
  EXPECT_NEAR(d.p95, 0.95 * D, 0.01 * D);
  EXPECT_NEAR(d.p99, 0.99 * D, 0.005 * D);
  EXPECT_NEAR(d.max, D, 0.002 * D);
  EXPECT_NEAR(d.mean, 0.5 * D, 0.01 * D);
  EXPECT_NEAR(d.farShare, 1 - 0.1 / D, 0.01);
  EXPECT_DOUBLE_EQ(d.farDistance, 0.1);
  // No threshold: no share.
  EXPECT_EQ(pointDistances(sampleSurface(a, 100, 7), b).farShare, 0);
  // Both ways through chamferDistance: b's far rim (beyond a's square) is mostly far.
  ChamferDistance c = chamferDistance(a, b, n, 0.1);
  EXPECT_NEAR(c.aToB.p99, 0.99 * D, 0.005 * D);
  EXPECT_GT(c.bToA.farShare, 0.8);
  EXPECT_GE(c.p99(), c.p90());
}

// Concentric spheres 0.05 apart: every distance is 0.05 both ways, so every quantile is,
// and the share beyond 3 voxels flips from 1 to 0 as 3 voxels passes 0.05.
TEST(SurfaceDistance, ConcentricSpheresShareFlipsAtTheGap) {
  EvalSurface in, out;
  testing::icosphere({0, 0, 0}, 1.0, 5, &in.positions, &in.triangles);
  testing::icosphere({0, 0, 0}, 1.05, 5, &out.positions, &out.triangles);
  for (double threshold : {0.045, 0.055}) {
    ChamferDistance c = chamferDistance(in, out, 20000, threshold);
    for (const DistanceStats* s : {&c.aToB, &c.bToA}) {
      EXPECT_NEAR(s->p90, 0.05, 2e-3);
      EXPECT_NEAR(s->p99, 0.05, 2e-3);
      EXPECT_EQ(s->farShare, threshold < 0.05 ? 1.0 : 0.0) << threshold;
    }
  }
}

// A hollow shell (outer r = 2, inner r = 1 facing in) is 1/(1 + 4) pocket by area.
TEST(SurfaceMeasures, PocketAreaShareOfAHollowShell) {
  EvalSurface s, inner;
  testing::icosphere({0, 0, 0}, 2.0, 5, &s.positions, &s.triangles);
  testing::icosphere({0, 0, 0}, 1.0, 5, &inner.positions, &inner.triangles);
  const int base = static_cast<int>(s.positions.size());
  s.positions.insert(s.positions.end(), inner.positions.begin(), inner.positions.end());
  for (auto t : inner.triangles) s.triangles.push_back({base + t[0], base + t[2], base + t[1]});
  SurfaceComponents c = surfaceComponents(s);
  EXPECT_EQ(c.pockets, 1);
  EXPECT_NEAR(c.pocketAreaShare, 0.2, 1e-9);
  EXPECT_NEAR(c.pocketArea, surfaceArea(inner), 1e-9);
  EXPECT_EQ(surfaceComponents(inner).pocketAreaShare, 0);
}

nlohmann::json readJson(const std::string& path) {
  return nlohmann::json::parse(testing::readText(path));
}

TEST(EvalCli, SkinnedReferenceAgainstItsOwnMeshAndAgainstRest) {
  testing::TempDir dir;
  const std::string file = dir.file("chain.gltf");
  testing::writeProceduralGltf(bentChain(), file);
  const std::string skin = " --skin " + file + " --clip Clip0 --frame 24 --fps 24";
  std::string out, err;
  ASSERT_EQ(testing::runCommand(kEval + skin + " --write-skinned " + dir.file("bent.ply"), &out,
                                &err),
            0)
      << err;
  EXPECT_NE(out.find("Clip0 at 1 s"), std::string::npos) << out;
  // The written mesh against the skinning: the same surface (float PLY).
  ASSERT_EQ(testing::runCommand(kEval + " --a " + dir.file("bent.ply") + skin +
                                    " --voxel-size 0.01 --drop-pockets -o " + dir.file("r.json"),
                                &out, &err),
            0)
      << err;
  EXPECT_NE(out.find("share beyond 3 voxels"), std::string::npos) << out;
  nlohmann::json j = readJson(dir.file("r.json"));
  EXPECT_EQ(j["format"], "charmix.eval/1");
  EXPECT_EQ(j["skinned_b"]["clip"], "Clip0");
  EXPECT_DOUBLE_EQ(j["skinned_b"]["time"].get<double>(), 1.0);
  EXPECT_EQ(j["skinned_b"]["keep_root_motion"], true);
  EXPECT_LT(j["chamfer"]["max"].get<double>(), 1e-5);
  EXPECT_EQ(j["chamfer"]["a_to_b"]["share_beyond_3_voxels"], 0.0);
  EXPECT_EQ(j["chamfer"]["pocket_area_share"]["a"], 0.0);
  EXPECT_TRUE(j["chamfer"]["b_to_a"].contains("p99_voxels"));
  // Against the rest pose the turned part is far: j1 and j2's parts, 1.6 of the 2.7 long
  // chain's area, are mostly beyond 3 voxels.
  ASSERT_EQ(testing::runCommand(kEval + " --a " + dir.file("bent.ply") + " --skin " + file +
                                    " --voxel-size 0.01 -o " + dir.file("r.json") + " --force",
                                &out, &err),
            0)
      << err;
  j = readJson(dir.file("r.json"));
  EXPECT_EQ(j["skinned_b"]["clip"], "rest");
  const double share = j["chamfer"]["a_to_b"]["share_beyond_3_voxels"].get<double>();
  EXPECT_GT(share, 0.4);
  EXPECT_LT(share, 0.8);
  // Flags that go with --skin exit 2 without it.
  EXPECT_EQ(testing::runCommand(kEval + " --a " + dir.file("bent.ply") + " --clip Clip0", &out,
                                &err),
            2);
  EXPECT_EQ(testing::runCommand(kEval + " --a " + dir.file("bent.ply") + " --b " +
                                    dir.file("bent.ply") + skin,
                                &out, &err),
            2);
}

// A second implementation: Blender's glTF importer and armature deformation on the fox's
// Run clip. Runs only where `blender` is installed.
TEST(SkinReference, BlenderDeformsTheFoxTheSameWay) {
  std::string out, err;
  if (testing::runCommand("command -v blender", &out, &err) != 0)
    GTEST_SKIP() << "blender is not on PATH";
  testing::TempDir dir;
  const std::string fox = std::string(CHARMIX_TEST_DATA) + "/characters/fox/Fox.glb";
  const std::string script =
      std::string(CHARMIX_TEST_DATA) + "/../../scripts/skin-reference-blender.py";
  for (const auto& [clip, frame] : {std::pair<std::string, double>{"Run", 7}, {"Survey", 40}}) {
    SkinReferenceSettings s;
    s.character = fox;
    s.clip = clip;
    s.frame = frame;
    s.fps = 24;
    SkinnedReference r = skinReference(s);
    char time[64];
    std::snprintf(time, sizeof time, "%.9g", r.time);
    const std::string txt = dir.file(clip + ".txt");
    ASSERT_EQ(testing::runCommand("blender -b --factory-startup --python-exit-code 1 --python " +
                                      script + " -- " + fox + " " + clip + " " + time + " " + txt,
                                  &out, &err),
              0)
        << err;
    std::vector<Vec3> theirs;
    std::istringstream in(testing::readText(txt));
    for (Vec3 p; in >> p.x >> p.y >> p.z;) theirs.push_back(p);
    const std::vector<Vec3>& ours = r.surface.positions;
    ASSERT_FALSE(theirs.empty());
    Box box;
    for (const Vec3& p : ours) box.extend(p);
    const double height = box.extents().y;
    // Vertex orders may differ (the importer splits and merges): nearest point both ways.
    auto farthestNearest = [](const std::vector<Vec3>& from, const std::vector<Vec3>& to) {
      double worst = 0;
      for (const Vec3& p : from) {
        double best = 1e300;
        for (const Vec3& q : to) best = std::min(best, length(p - q));
        worst = std::max(worst, best);
      }
      return worst;
    };
    const double dev = std::max(farthestNearest(ours, theirs), farthestNearest(theirs, ours));
    std::printf("  blender %s frame %g (%.4f s): %zu vs %zu vertices, max deviation %.3g = %.3g "
                "of the height %.4g\n",
                clip.c_str(), frame, r.time, ours.size(), theirs.size(), dev, dev / height, height);
    EXPECT_LT(dev, 1e-3 * height) << clip;
    // The pose is not the rest pose (the comparison would be empty otherwise).
    s.clip = "";
    EXPECT_GT(farthestNearest(ours, skinReference(s).surface.positions), 1e-2 * height) << clip;
  }
}

}  // namespace
}  // namespace charmix
