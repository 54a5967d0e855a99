// Surface metrics on shapes whose answers are known in closed form.
#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.h"
#include "eval/silhouette.h"
#include "eval/surface_distance.h"
#include "eval/surface_measures.h"
#include "testkit/procedural_mesh.h"

namespace charmix {
namespace {

constexpr double kPi = 3.14159265358979323846;

EvalSurface sphere(Vec3 c, double r, int levels = 5) {
  EvalSurface s;
  s.file = "sphere";
  testing::icosphere(c, r, levels, &s.positions, &s.triangles);
  return s;
}

EvalSurface translated(EvalSurface s, Vec3 d) {
  for (Vec3& p : s.positions) p += d;
  return s;
}

// Level 5 icosphere: chords sag by under 2e-4 of the radius, so 2e-3 bounds every error
// the tessellation makes in these tests.
constexpr double kTess = 2e-3;

TEST(SurfaceMeasures, SphereAreaAndVolumeMatchTheFormulas) {
  const double r = 1.7;
  EvalSurface s = sphere({3, -2, 5}, r);
  EXPECT_NEAR(surfaceArea(s), 4 * kPi * r * r, kTess * 4 * kPi * r * r);
  EXPECT_NEAR(enclosedVolume(s), 4.0 / 3 * kPi * r * r * r, kTess * 4.0 / 3 * kPi * r * r * r);
  SurfaceComponents c = surfaceComponents(s);
  EXPECT_EQ(c.total, 1);
  EXPECT_EQ(c.solids, 1);
  EXPECT_EQ(c.pockets, 0);
}

TEST(SurfaceMeasures, HollowShellCountsASolidAndAPocket) {
  EvalSurface s = sphere({0, 0, 0}, 2.0);
  EvalSurface inner = sphere({0, 0, 0}, 1.0);
  int base = static_cast<int>(s.positions.size());
  s.positions.insert(s.positions.end(), inner.positions.begin(), inner.positions.end());
  for (auto t : inner.triangles)
    s.triangles.push_back({base + t[0], base + t[2], base + t[1]});  // facing in
  EvalSurface far = sphere({10, 0, 0}, 0.5, 3);
  base = static_cast<int>(s.positions.size());
  s.positions.insert(s.positions.end(), far.positions.begin(), far.positions.end());
  for (auto t : far.triangles) s.triangles.push_back({base + t[0], base + t[1], base + t[2]});
  SurfaceComponents c = surfaceComponents(s);
  EXPECT_EQ(c.total, 3);
  EXPECT_EQ(c.solids, 2);
  EXPECT_EQ(c.pockets, 1);
  const double v = 4.0 / 3 * kPi * (8 - 1), vFar = 4.0 / 3 * kPi * 0.125;
  EXPECT_NEAR(enclosedVolume(s), v + vFar, 1e-2 * v);
  // Without the pocket, the shell is the outer sphere and the far ball.
  int dropped = -1;
  EvalSurface outer = withoutPockets(s, &dropped);
  EXPECT_EQ(dropped, 1);
  EXPECT_EQ(outer.triangles.size(), s.triangles.size() - inner.triangles.size());
  EXPECT_EQ(surfaceComponents(outer).pockets, 0);
  EXPECT_NEAR(enclosedVolume(outer), 4.0 / 3 * kPi * 8 + vFar, 1e-2 * v);
}

TEST(SurfaceDistance, LeavingOutPocketsMeasuresTheOuterSurface) {
  EvalSurface ball = sphere({0, 0, 0}, 2.0), hollow = ball, inner = sphere({0, 0, 0}, 1.0);
  const int base = static_cast<int>(hollow.positions.size());
  hollow.positions.insert(hollow.positions.end(), inner.positions.begin(), inner.positions.end());
  for (auto t : inner.triangles)
    hollow.triangles.push_back({base + t[0], base + t[2], base + t[1]});
  // A fifth of the hollow shell's area is the pocket, 1 away from the ball's surface.
  ChamferDistance with = chamferDistance(hollow, ball, 8000);
  EXPECT_NEAR(with.aToB.max, 1.0, 2 * kTess);
  EXPECT_NEAR(with.aToB.p95, 1.0, 2 * kTess);
  EXPECT_NEAR(with.aToB.mean, 0.2, 0.02);
  ChamferDistance without = chamferDistance(withoutPockets(hollow), ball, 8000);
  EXPECT_LT(without.max(), 1e-9);
}

TEST(SurfaceMeasures, SeamSplitVerticesAreWeldedIntoOneComponent) {
  EvalSurface s = sphere({0, 0, 0}, 1.0, 2);
  // Give every triangle its own copy of its corners, as a PLY with UV seams everywhere.
  EvalSurface split;
  for (const auto& t : s.triangles) {
    int base = static_cast<int>(split.positions.size());
    for (int k : t) split.positions.push_back(s.positions[k]);
    split.triangles.push_back({base, base + 1, base + 2});
  }
  EXPECT_EQ(surfaceComponents(split).total, 1);
}

TEST(SurfaceDistance, ConcentricSpheresAreTheirRadiiApartBothWays) {
  EvalSurface inner = sphere({0.3, 0.1, -0.2}, 1.0), outer = sphere({0.3, 0.1, -0.2}, 1.5);
  ChamferDistance d = chamferDistance(inner, outer, 20000);
  for (const DistanceStats* s : {&d.aToB, &d.bToA}) {
    EXPECT_EQ(s->samples, 20000);
    EXPECT_NEAR(s->mean, 0.5, 1.5 * kTess);
    EXPECT_NEAR(s->p95, 0.5, 1.5 * kTess);
    EXPECT_NEAR(s->max, 0.5, 1.5 * kTess);
  }
  EXPECT_NEAR(d.mean(), 0.5, 1.5 * kTess);
  // Identical surfaces: zero up to the tessellation (different samples, same triangles).
  ChamferDistance same = chamferDistance(inner, inner, 5000);
  EXPECT_LT(same.max(), 1e-9);
}

TEST(SurfaceDistance, TranslatedSphereFollowsTheClosedForm) {
  // A point of A at polar angle theta (cos = u, uniform over [-1, 1] for area-uniform
  // points) lies |sqrt(r^2 + d^2 - 2 r d u) - r| from B, the sphere moved by d.
  const double r = 1.0, shift = 0.2;
  EvalSurface a = sphere({0, 0, 0}, r), b = translated(a, {shift, 0, 0});
  std::vector<double> expect;
  const int n = 200000;
  double mean = 0;
  for (int i = 0; i < n; ++i) {
    double u = -1 + 2 * (i + 0.5) / n;
    expect.push_back(std::abs(std::sqrt(r * r + shift * shift - 2 * r * shift * u) - r));
    mean += expect.back() / n;
  }
  const double p95 = quantile(expect, 0.95);
  ChamferDistance d = chamferDistance(a, b, 40000);
  for (const DistanceStats* s : {&d.aToB, &d.bToA}) {
    EXPECT_NEAR(s->mean, mean, 0.01 * mean + kTess);
    EXPECT_NEAR(s->p95, p95, 0.01 * p95 + kTess);
    EXPECT_NEAR(s->max, shift, kTess);
  }
  EXPECT_GT(d.mean(), 0.4 * shift);  // a wrong answer (0, or the shift itself) fails
  EXPECT_LT(d.mean(), 0.6 * shift);
}

TEST(SurfaceDistance, SamplesAreUniformByAreaAndReproducible) {
  // A 1x1 square next to a 3x1 rectangle: three quarters of the points land on the second.
  EvalSurface s;
  s.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                 {2, 0, 0}, {5, 0, 0}, {5, 1, 0}, {2, 1, 0}};
  s.triangles = {{0, 1, 2}, {0, 2, 3}, {4, 5, 6}, {4, 6, 7}};
  std::vector<Vec3> p = sampleSurface(s, 40000, 7);
  ASSERT_EQ(p.size(), 40000u);
  int right = 0;
  for (const Vec3& q : p) {
    EXPECT_TRUE((q.x >= 0 && q.x <= 1) || (q.x >= 2 && q.x <= 5)) << q.x;
    right += q.x >= 2;
  }
  EXPECT_NEAR(right / 40000.0, 0.75, 0.01);
  std::vector<Vec3> again = sampleSurface(s, 40000, 7);
  EXPECT_EQ(again[123].x, p[123].x);
  EXPECT_EQ(again[39999].y, p[39999].y);
}

TEST(SurfaceDistance, OuterSamplesLeaveOutSurfaceInsideTheMeshsOwnSolid) {
  // Two closed boxes that interpenetrate, as a skinned limb pushed into a body: A =
  // [0,2]x[0,1]x[0,1] (area 10), B = [1,3]x[.25,.75]x[.25,.75] (area 4.5). Inside the
  // other lie B's four sides over x in [1, 2] (2) and its end at x = 1 (0.25), and the
  // 0.5 x 0.5 window of A's end at x = 2 (0.25): 2.5 of 14.5.
  EvalSurface s;
  testing::boxMesh({0, 0, 0}, {2, 1, 1}, &s.positions, &s.triangles);
  std::vector<Vec3> bp;
  std::vector<std::array<int, 3>> bt;
  testing::boxMesh({1, 0.25, 0.25}, {3, 0.75, 0.75}, &bp, &bt);
  const int offset = static_cast<int>(s.positions.size());
  s.positions.insert(s.positions.end(), bp.begin(), bp.end());
  for (auto t : bt) s.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  double inner = -1;
  std::vector<Vec3> p = sampleOuterSurface(s, 50000, 3, &inner);
  EXPECT_NEAR(inner, 2.5 / 14.5, 0.01);
  EXPECT_EQ(p.size(), static_cast<size_t>(std::lround(50000 * (1 - inner))));
  for (const Vec3& q : p) {
    const bool insideA = q.x > 1e-6 && q.x < 2 - 1e-6 && q.y > 1e-6 && q.y < 1 - 1e-6 &&
                         q.z > 1e-6 && q.z < 1 - 1e-6;
    const bool insideB = q.x > 1 + 1e-6 && q.x < 3 - 1e-6 && q.y > 0.25 + 1e-6 &&
                         q.y < 0.75 - 1e-6 && q.z > 0.25 + 1e-6 && q.z < 0.75 - 1e-6;
    ASSERT_FALSE(insideA || insideB) << q.x << " " << q.y << " " << q.z;
  }
  // A single closed box has no surface inside itself.
  EvalSurface box;
  testing::boxMesh({0, 0, 0}, {2, 1, 1}, &box.positions, &box.triangles);
  EXPECT_EQ(sampleOuterSurface(box, 20000, 3, &inner).size(), 20000u);
  EXPECT_EQ(inner, 0);
}

TEST(SurfaceDistance, QuantileIsTheNearestRank) {
  std::vector<double> v;
  for (int i = 1; i <= 100; ++i) v.push_back(101 - i);
  EXPECT_EQ(quantile(v, 0.95), 95);
  EXPECT_EQ(quantile(v, 1.0), 100);
  EXPECT_EQ(quantile(v, 0.0), 1);
  EXPECT_EQ(quantile({}, 0.5), 0);
}

ExrFrame square(int w, int h, int x0, int y0, int x1, int y1, float a = 1) {
  ExrFrame f;
  f.width = w;
  f.height = h;
  f.rgba.assign(size_t(w) * h * 4, 0.f);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) f.rgba[4 * (size_t(y) * w + x) + 3] = a;
  return f;
}

TEST(Silhouette, OverlappingSquaresGiveTheirIou) {
  // 10x10 and 10x10 squares overlapping in 5x10: IoU = 50 / 150.
  SilhouetteOverlap o =
      silhouetteOverlap(square(40, 30, 0, 0, 10, 10), square(40, 30, 5, 0, 15, 10), 0.5, "b");
  EXPECT_EQ(o.pixelsA, 100);
  EXPECT_EQ(o.pixelsB, 100);
  EXPECT_EQ(o.intersection, 50);
  EXPECT_EQ(o.unions, 150);
  EXPECT_DOUBLE_EQ(o.iou, 50.0 / 150.0);
  EXPECT_DOUBLE_EQ(o.softIou, 50.0 / 150.0);
  // Half coverage is outside at threshold 0.5 but counts half in the soft IoU.
  SilhouetteOverlap h =
      silhouetteOverlap(square(8, 8, 0, 0, 8, 8), square(8, 8, 0, 0, 8, 8, 0.25f), 0.5, "b");
  EXPECT_EQ(h.iou, 0);
  EXPECT_DOUBLE_EQ(h.softIou, 0.25);
  EXPECT_DOUBLE_EQ(
      silhouetteOverlap(square(8, 8, 1, 1, 4, 4), square(8, 8, 1, 1, 4, 4), 0.5, "b").iou, 1.0);
}

TEST(Silhouette, DifferentSizesNameTheFieldOfTheSecondFile) {
  try {
    silhouetteOverlap(square(8, 8, 0, 0, 1, 1), square(8, 9, 0, 0, 1, 1), 0.5, "other.exr");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "other.exr");
    EXPECT_EQ(e.field(), "height");
  }
}

}  // namespace
}  // namespace charmix
