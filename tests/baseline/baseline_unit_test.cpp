// Baselines on shapes whose interpolants are known: balls that grow, move or both.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "baseline/baseline.h"
#include "baseline/conv_wasserstein.h"
#include "baseline/field_ops.h"
#include "core/errors.h"
#include "core/skeleton.h"
#include "io/ply.h"
#include "testkit/procedural_mesh.h"
#include "testkit/temp_dir.h"
#include "voxelize/voxelize.h"

namespace charmix {
namespace {

using testing::PartSpec;
using testing::TempDir;

/// Signed distance to a ball of radius r (voxels) about c on an n^3 lattice of unit step.
DenseField ball(int n, Vec3 c, double r) {
  DenseField f = DenseField::make({n, n, n}, {0, 0, 0}, 1.0, 0.f);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        f.values[f.index(i, j, k)] = static_cast<float>(length(f.position(i, j, k) - c) - r);
  return f;
}

/// Mean distance from c to the zero crossing of f along the 6 axis rays and 8 diagonals.
double meanRadius(const DenseField& f, Vec3 c, double* spread) {
  std::vector<double> radii;
  for (int d = 0; d < 14; ++d) {
    Vec3 dir = d < 6 ? Vec3{d == 0 ? 1. : d == 1 ? -1. : 0, d == 2 ? 1. : d == 3 ? -1. : 0, d == 4 ? 1. : d == 5 ? -1. : 0}
                     : normalize(Vec3{(d - 6) & 1 ? 1. : -1., (d - 6) & 2 ? 1. : -1., (d - 6) & 4 ? 1. : -1.});
    double prev = f.sample(c, 1e9), step = 0.05;
    for (double s = step; s < f.n[0]; s += step) {
      double v = f.sample(c + dir * s, 1e9);
      if (prev < 0 && v >= 0) {
        radii.push_back(s - step * v / (v - prev));
        break;
      }
      prev = v;
    }
  }
  double mean = 0, lo = 1e9, hi = -1e9;
  for (double r : radii) {
    mean += r / radii.size();
    lo = std::min(lo, r);
    hi = std::max(hi, r);
  }
  if (spread) *spread = hi - lo;
  EXPECT_EQ(radii.size(), 14u) << "every ray leaves the shape";
  return mean;
}

TEST(ConvWasserstein, ConcentricBallsInterpolateToTheLerpedRadius) {
  // Uniform balls r0 -> r1: the optimal map is x -> x r1 / r0, so the displacement
  // interpolant is the ball of radius lerp(r0, r1, t).
  const int n = 32;
  const Vec3 c{15.5, 15.5, 15.5};
  for (double t : {0.0, 0.5, 1.0}) {
    WassersteinStats st;
    DenseField f = convWassersteinInterpolate(ball(n, c, 5), ball(n, c, 10), t, {}, &st);
    double spread = 0, r = meanRadius(f, c, &spread);
    std::printf("[ cw ] balls t=%g: radius %.3f (want %.1f), spread %.3f, %d iterations, sigma %.2f, %.2f s\n",
                t, r, 5 + 5 * t, spread, st.iterations, st.sigma, st.seconds);
    EXPECT_NEAR(r, 5 + 5 * t, 0.5);
    EXPECT_LT(spread, 1.0);
    EXPECT_GT(st.iterations, 0);
  }
}

TEST(ConvWasserstein, TranslatedBallMovesAlongTheStraightLine) {
  const int n = 32;
  const Vec3 a{9, 15.5, 15.5}, b{22, 15.5, 15.5};
  WassersteinStats st;
  DenseField f = convWassersteinInterpolate(ball(n, a, 5), ball(n, b, 5), 0.5, {}, &st);
  const Vec3 mid = lerp(a, b, 0.5);
  double spread = 0, r = meanRadius(f, mid, &spread);
  std::printf("[ cw ] translated ball t=0.5: radius %.3f about the midpoint, spread %.3f, %d iterations\n", r,
              spread, st.iterations);
  // A lerp of the two fields would pinch toward the two ends; transport keeps the ball.
  EXPECT_NEAR(r, 5, 0.5);
  EXPECT_LT(spread, 1.0);
}

TEST(ConvWasserstein, RefusesAKernelBelowAQuarterVoxel) {
  WassersteinSettings s;
  s.sigma = 0.2;
  EXPECT_THROW(wassersteinBarycentre(ball(16, {8, 8, 8}, 3), ball(16, {8, 8, 8}, 4), 0.5, s, nullptr),
               ConfigError);
}

TEST(LevelSetMorph, BallGrowsTowardTheTargetExponentially) {
  // Speed = the target's distance |x| - r1: within the band the radius obeys
  // dr/dtau = r1 - r, so r(tau) = r1 + (r0 - r1) exp(-tau).
  const int n = 32;
  const Vec3 c{15.5, 15.5, 15.5};
  const double r0 = 6, r1 = 7.5;
  for (double tau : {0.5, 1.0, 2.0}) {
    MorphSettings s;
    s.fixedTime = tau;
    MorphStats st;
    DenseField f = morphLevelSet(ball(n, c, r0), ball(n, c, r1), 0, s, &st);
    double spread = 0, r = meanRadius(f, c, &spread);
    const double want = r1 + (r0 - r1) * std::exp(-tau);
    std::printf("[ morph ] tau=%g: radius %.3f (want %.3f), spread %.3f, %zu CFL steps\n", tau, r, want, spread,
                st.cflSteps);
    EXPECT_NEAR(r, want, 0.15);
  }
}

TEST(LevelSetMorph, FullMorphReachesTheTargetAndZeroStaysTheSource) {
  const int n = 32;
  const Vec3 c{15.5, 15.5, 15.5};
  DenseField src = ball(n, {11, 15.5, 15.5}, 5), dst = ball(n, c, 8);
  MorphStats st;
  DenseField end = morphLevelSet(src, dst, 1.0, {}, &st);
  double spread = 0, r = meanRadius(end, c, &spread);
  std::printf("[ morph ] T* %.2f, residual %.3f voxels, end radius %.3f, %zu CFL steps\n", st.totalTime,
              st.residual, r, st.cflSteps);
  EXPECT_TRUE(st.converged);
  EXPECT_LE(st.residual, 0.5);
  EXPECT_NEAR(r, 8, 0.3);
  DenseField start = morphLevelSet(src, dst, 0.0, {}, nullptr);
  EXPECT_NEAR(meanRadius(start, {11, 15.5, 15.5}, nullptr), 5, 0.1);
}

/// Lattice points where two fields disagree on inside and outside.
size_t signMismatch(const DenseField& a, const DenseField& b) {
  size_t n = 0;
  for (size_t x = 0; x < a.size(); ++x) n += (a.values[x] < 0) != (b.values[x] < 0);
  return n;
}

/// The union (min) of two fields.
DenseField unite(DenseField a, const DenseField& b) {
  for (size_t x = 0; x < a.size(); ++x) a.values[x] = std::min(a.values[x], b.values[x]);
  return a;
}

TEST(LevelSetMorph, AStalledFrontIsFinishedIntoTheTargetContinuously) {
  // The target has a second ball the front cannot reach (speed > 0 all the way to it):
  // advection stalls, and a lerp into the target covers the rest of t.
  const int n = 40;
  DenseField src = ball(n, {12, 19.5, 19.5}, 6);
  DenseField dst = unite(ball(n, {12, 19.5, 19.5}, 7), ball(n, {31, 19.5, 19.5}, 4));
  MorphStats st;
  DenseField end = morphLevelSet(src, dst, 1.0, {}, &st);
  std::printf("[ morph ] stalled: T* %.2f, finish t %.3f, residual %.2f voxels, end mismatch %zu points\n",
              st.totalTime, st.finishT, st.residual, signMismatch(end, dst));
  EXPECT_FALSE(st.converged);
  EXPECT_GT(st.finishT, 0.1);
  EXPECT_LT(st.finishT, 0.9);
  EXPECT_EQ(signMismatch(end, dst), 0u);  // t = 1 is the target
  EXPECT_EQ(signMismatch(morphLevelSet(src, dst, 0.0, {}, nullptr), src), 0u);
  // No jump where advection hands over: just before and after finishT differ by a sliver
  // of the whole way (the symmetric difference is the measure t follows).
  DenseField before = morphLevelSet(src, dst, st.finishT - 0.01, {}, nullptr);
  DenseField after = morphLevelSet(src, dst, st.finishT + 0.01, {}, nullptr);
  const double whole = double(signMismatch(src, dst));
  std::printf("[ morph ] across finish t: %zu of %.0f points change\n", signMismatch(before, after), whole);
  EXPECT_LT(signMismatch(before, after), 0.1 * whole);
}

TEST(ConvWasserstein, EndpointsAreTheInputsEvenForThinParts) {
  // A ball with a rod two voxels thick, into a larger ball: sharpened to the entropy of
  // the input it stands on and cut where the density is, each endpoint keeps its shape
  // (sharpened only to the larger input's entropy, the rod eroded at t = 0).
  const int n = 32;
  DenseField rod = ball(n, {10, 15.5, 15.5}, 5);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        Vec3 p = rod.position(i, j, k);
        double d = std::max({std::abs(p.y - 15.5) - 1.0, std::abs(p.z - 15.5) - 1.0, std::abs(p.x - 20) - 8.0});
        float& v = rod.values[rod.index(i, j, k)];
        v = std::min(v, static_cast<float>(d));
      }
  DenseField other = ball(n, {15.5, 15.5, 15.5}, 7);
  const double whole = double(signMismatch(rod, other));
  WassersteinSettings s;
  s.sigma = 1;
  for (double t : {0.0, 1.0}) {
    WassersteinStats st;
    const size_t off = signMismatch(convWassersteinInterpolate(rod, other, t, s, &st), t == 0 ? rod : other);
    std::printf("[ cw ] t=%g: %zu points off the input of %.0f between them (%d iterations)\n", t, off, whole,
                st.iterations);
    EXPECT_LT(off, 0.05 * whole) << "t=" << t;
  }
}

PartSpec ballCharacter(double r, Vec3 head) {
  PartSpec p;
  p.name = "ball";
  p.head = head;
  testing::icosphere({0, 0, 0}, r, 4, &p.positions, &p.triangles);
  return p;
}

struct MeshRadius {
  double mean = 0, minR = 1e9, maxR = 0;
  Box box;
};
MeshRadius radius(const PlyMesh& m) {
  MeshRadius r;
  for (const Vec3& v : m.positions) {
    double l = length(v);
    r.mean += l / m.positions.size();
    r.minR = std::min(r.minR, l);
    r.maxR = std::max(r.maxR, l);
    r.box.extend(v);
  }
  return r;
}

/// A one-ball character in `dir`, voxelized beside its rig.json (parts.vdb) once.
void writeBall(const std::string& dir, const std::string& name, double r, Vec3 head) {
  testing::writeRigidCharacter(dir, name, {ballCharacter(r, head)});
  VoxelizeSettings v;
  v.rigPath = dir + "/rig.json";
  v.outputPath = dir + "/parts.vdb";
  v.resolution = 64;
  runVoxelize(v);
}

BaselineResult run(const TempDir& d, const std::string& method, double t, const std::string& a,
                   const std::string& b, PlyMesh* mesh, int resolution = 40) {
  BaselineSettings s;
  s.method = method;
  s.source = d.file(a);
  s.target = d.file(b);
  s.t = t;
  s.outputPath = d.file(method + ".vdb");
  s.meshPath = d.file(method + ".ply");
  s.resolution = resolution;
  s.voxelizeResolution = 64;
  s.force = true;
  BaselineResult r = runBaseline(s);
  *mesh = readPly(s.meshPath);
  return r;
}

TEST(Baselines, BallsOfTwoSizesGiveTheLerpedRadiusInTheWorld) {
  // Normalised by rest height about the root head, two balls are one shape: every method
  // must return it, placed back at the lerped root and height: radius lerp(1, 2, t).
  TempDir d;
  writeBall(d.file("a"), "a", 1.0, {0, -1.0, 0});
  writeBall(d.file("b"), "b", 2.0, {0, -2.0, 0});
  for (const char* method : {"sdf-lerp", "levelset-morph", "conv-wasserstein"})
    for (double t : {0.0, 0.5, 1.0}) {
      PlyMesh m;
      BaselineResult r = run(d, method, t, "a", "b", &m);
      MeshRadius mr = radius(m);
      std::printf("[ balls ] %s t=%g: radius %.3f..%.3f (want %.2f), voxel %.4f\n", method, t, mr.minR, mr.maxR,
                  1 + t, r.voxelSize);
      EXPECT_LT(std::abs(mr.mean - (1 + t)), 0.5 * r.voxelSize) << method << " t " << t;
      EXPECT_LT(std::max(mr.maxR - (1 + t), (1 + t) - mr.minR), 1.0 * r.voxelSize) << method << " t " << t;
    }
}

TEST(Baselines, BallMovedAgainstItsRootLerpsToAnEllipsoidOrTransportsAsABall) {
  // a: the root head at the ball's bottom; b: at its centre. Normalised, b's ball sits half a
  // height lower, so at t = 0.5 the two balls (radius 1/2, centres 1/2 apart) are blended about
  // the world origin. The SDF lerp is the set where the mean distance to the two centres is 1,
  // an ellipsoid with semi-axes 1 (along y) and sqrt(3)/2; transport moves the ball whole.
  TempDir d;
  writeBall(d.file("a"), "a", 1.0, {0, -1.0, 0});
  writeBall(d.file("b"), "b", 1.0, {0, 0, 0});
  PlyMesh m;
  BaselineResult r = run(d, "sdf-lerp", 0.5, "a", "b", &m);
  MeshRadius e = radius(m);
  std::printf("[ move ] sdf-lerp: box x %.3f..%.3f y %.3f..%.3f\n", e.box.min.x, e.box.max.x, e.box.min.y,
              e.box.max.y);
  EXPECT_NEAR(e.box.max.y, 1.0, r.voxelSize);
  EXPECT_NEAR(e.box.min.y, -1.0, r.voxelSize);
  EXPECT_NEAR(e.box.max.x, std::sqrt(3.0) / 2, r.voxelSize);
  EXPECT_NEAR(e.box.min.x, -std::sqrt(3.0) / 2, r.voxelSize);
  // Transport over half a height converges in O((distance / sigma)^2) iterations: coarser.
  r = run(d, "conv-wasserstein", 0.5, "a", "b", &m, 24);
  MeshRadius w = radius(m);
  std::printf("[ move ] conv-wasserstein: radius %.3f..%.3f, %d iterations\n", w.minR, w.maxR, r.iterations);
  EXPECT_NEAR(w.mean, 1.0, 0.5 * r.voxelSize);
  EXPECT_LT(w.maxR - w.minR, 1.5 * r.voxelSize);
}

}  // namespace
}  // namespace charmix
