// Blending shapes whose in-betweens are known exactly: spheres, boxes, a vanishing part.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "blend/blend.h"
#include "io/correspondence_json.h"
#include "io/ply.h"
#include "pose/pose_stage.h"
#include "testkit/procedural_mesh.h"
#include "testkit/temp_dir.h"
#include "unify/unify.h"
#include "voxelize/voxelize.h"

namespace charmix {
namespace {

using testing::PartSpec;
using testing::TempDir;

/// Voxelizes both characters under `dir`, writes the given pairs, and blends the rest
/// pose at each t; returns the meshes. `each`, when given, sees every t's settings and
/// result while that t's pose is on disk.
std::vector<PlyMesh> blendAt(
    const TempDir& dir, const std::vector<CorrespondencePair>& pairs, const std::vector<double>& ts,
    double* voxel,
    const std::function<void(double t, const BlendSettings&, const BlendResult&)>& each = {}) {
  for (const char* c : {"a", "b"}) {
    VoxelizeSettings v;
    v.rigPath = dir.file(std::string(c) + "/rig.json");
    v.outputPath = dir.file(std::string(c) + "/parts.vdb");
    v.resolution = 64;
    *voxel = runVoxelize(v).voxelSize;
  }
  Correspondence c;
  c.source = {"a", dir.file("a/rig.json"), 0};
  c.target = {"b", dir.file("b/rig.json"), 0};
  c.pairs = pairs;
  writeCorrespondenceJson(dir.file("corr.json"), c);
  std::vector<PlyMesh> out;
  for (double t : ts) {
    UnifySettings us;
    us.correspondencePath = dir.file("corr.json");
    us.t = t;
    us.outputPath = dir.file("u.json");
    us.force = true;
    runUnify(us);
    PoseSettings ps;
    ps.unifiedPath = us.outputPath;
    ps.outputPath = dir.file("p.json");
    ps.force = true;
    runPose(ps);
    BlendSettings bs;
    bs.posePath = ps.outputPath;
    bs.mode = "rigid";  // hand-made rigs with no character file behind them: no skinning
    bs.outputPath = dir.file("f.vdb");
    bs.meshPath = dir.file("f.ply");
    bs.force = true;
    BlendResult r = runBlend(bs);
    *voxel = r.voxelSize;
    if (each) each(t, bs, r);
    out.push_back(readPly(bs.meshPath));
  }
  return out;
}

PartSpec sphere(const char* name, double r) {
  PartSpec p;
  p.name = name;
  p.head = {0, -r, 0};  // the bone runs up through the sphere
  testing::icosphere({0, 0, 0}, r, 4, &p.positions, &p.triangles);
  return p;
}

TEST(BlendExact, SpheresBlendToTheLerpedRadius) {
  TempDir d;
  testing::writeRigidCharacter(d.file("a"), "a", {sphere("ball", 1.0)});
  testing::writeRigidCharacter(d.file("b"), "b", {sphere("ball", 2.0)});
  double h = 0;
  std::vector<double> ts{0.0, 0.25, 0.5, 1.0};
  std::vector<PlyMesh> m = blendAt(d, {{"one_to_one", {"ball"}, {"ball"}, -1}}, ts, &h);
  for (size_t i = 0; i < ts.size(); ++i) {
    double r = 1.0 + ts[i];
    double worst = 0;
    for (const Vec3& v : m[i].positions) worst = std::max(worst, std::abs(length(v) - r));
    EXPECT_LT(worst, 1.0 * h) << "t " << ts[i];  // within a voxel everywhere
    EXPECT_GT(m[i].positions.size(), 500u);
  }
}

PartSpec box(const char* name, Vec3 lo, Vec3 hi, int parent = -1) {
  PartSpec p;
  p.name = name;
  p.parent = parent;
  p.head = {0.5 * (lo.x + hi.x), lo.y, 0.5 * (lo.z + hi.z)};
  testing::boxMesh(lo, hi, &p.positions, &p.triangles);
  return p;
}

TEST(BlendExact, BoxMapsOntoTheLerpedBox) {
  TempDir d;
  testing::writeRigidCharacter(d.file("a"), "a", {box("body", {-0.5, 0, -0.25}, {0.5, 2, 0.25})});
  testing::writeRigidCharacter(d.file("b"), "b", {box("body", {-1, 0, -1}, {1, 1, 1})});
  double h = 0;
  std::vector<PlyMesh> m = blendAt(d, {{"one_to_one", {"body"}, {"body"}, -1}}, {0.5}, &h);
  Box got;
  for (const Vec3& v : m[0].positions) got.extend(v);
  // Shapes lerp at a common size, then scale to the lerped height H = 1.5: a (2 tall)
  // counts half size, b (1 tall) full, so x: 1.5 * lerp(0.25, 1, 0.5) = 0.9375,
  // z: 1.5 * lerp(0.125, 1, 0.5) = 0.84375, y: 0 .. 1.5.
  const Vec3 lo{-0.9375, 0, -0.84375}, hi{0.9375, 1.5, 0.84375};
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(got.min[a], lo[a], 0.75 * h) << a;
    EXPECT_NEAR(got.max[a], hi[a], 0.75 * h) << a;
  }
}

/// a: a unit-cube body with a tail (1 long, `tailHalfWidth` either side) along +y above
/// it; b: the body alone. Returns the pairs: body to body, the tail to void.
std::vector<CorrespondencePair> bodyWithTail(const TempDir& d, double tailHalfWidth) {
  const double w = tailHalfWidth;
  testing::writeRigidCharacter(d.file("a"), "a",
                               {box("body", {-0.5, 0, -0.5}, {0.5, 1, 0.5}),
                                box("tail", {-w, 1, -w}, {w, 2, w}, 0)});
  testing::writeRigidCharacter(d.file("b"), "b", {box("body", {-0.5, 0, -0.5}, {0.5, 1, 0.5})});
  return {{"one_to_one", {"body"}, {"body"}, -1}, {"one_to_void", {"tail"}, {}, -1}};
}

TEST(BlendExact, VirtualPartShrinksToNothingAtItsVoidEnd) {
  TempDir d;
  double h = 0;
  std::vector<double> ts{0.0, 0.5, 1.0};
  std::vector<PlyMesh> m = blendAt(d, bodyWithTail(d, 0.1), ts, &h);
  auto tailTop = [](const PlyMesh& mesh) {
    double top = -1e9;
    for (const Vec3& v : mesh.positions) top = std::max(top, v.y);
    return top;
  };
  // At t = 0.5 the unified height is 1.5 (a is 2 tall, b 1): the body spans y 0..1.125
  // (1.5 * lerp(1/2, 1/1, 0.5)), centre 0.5625. The tail is a's scaled by one half about
  // that centre: its joint (on the body's top, 1.125) at 0.5625 + 0.5 * 0.5625 = 0.84375,
  // its length (a's 1 at a's scale 0.75) halved to 0.375: the top at 1.21875.
  EXPECT_NEAR(tailTop(m[0]), 2.0, 0.75 * h);      // the whole tail
  EXPECT_NEAR(tailTop(m[1]), 1.21875, 0.75 * h);  // half as long, sinking into the body
  EXPECT_NEAR(tailTop(m[2]), 1.0, 0.75 * h);   // gone: only the body's top remains
  // Attached while it shrinks: the tail's surface starts right at the body's top
  // (shrinking about its own centre would leave a gap and a floating tail).
  const double bodyTop = 1.125;
  double lowest = 1e9;
  for (const Vec3& v : m[1].positions)
    if (v.y > bodyTop + 0.5 * h && std::abs(v.x) < 0.15 && std::abs(v.z) < 0.15) lowest = std::min(lowest, v.y);
  EXPECT_LT(lowest, bodyTop + 2 * h);
}

// A virtual part near its void end is squeezed along its length only: a tail 0.6 wide and
// 1 long, at t = 0.95 a twentieth as long, has its field steepened about twenty times
// along it, far past the slope 1 the blend first chooses its cells for. Every lattice
// voxel within the band's reach is still found. (Here the cells slope 1 chooses already
// hold the whole band; no case tried needed the following from cell to cell.)
TEST(BlendExact, SqueezedVirtualPartKeepsEveryBandVoxel) {
  TempDir d;
  double h = 0;
  int checked = 0;
  blendAt(d, bodyWithTail(d, 0.3), {0.9, 0.95}, &h,
          [&](double t, const BlendSettings& bs, const BlendResult& r) {
            BlendField field(bs);
            // Brute force over a box holding the whole in-between (1 wide, at most 2 tall).
            size_t inBand = 0;
            const int n = static_cast<int>(std::ceil(1.0 / r.voxelSize));
            for (int i = -n; i <= n; ++i)
              for (int j = -n / 2; j <= 5 * n / 2; ++j)
                for (int k = -n; k <= n; ++k)
                  inBand +=
                      std::abs(field.value(Vec3{double(i), double(j), double(k)} * r.voxelSize)) <=
                      4 * r.voxelSize;
            EXPECT_GT(inBand, 1000u) << t;
            EXPECT_EQ(r.bandVoxels, inBand) << t;
            ++checked;
          });
  EXPECT_EQ(checked, 2);
}

}  // namespace
}  // namespace charmix
