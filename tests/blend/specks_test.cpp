// Specks: solid pieces thinner than a voxel go, pieces the lattice can hold stay.
#include "blend/specks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>

namespace charmix {
namespace {

/// The band (|v| <= 4 voxels) of a union of spheres sampled on a unit lattice.
SurfaceBand spheres(const std::vector<std::pair<Vec3, double>>& balls) {
  SurfaceBand band;
  band.voxelSize = 1;
  for (int i = -20; i <= 40; ++i)
    for (int j = -20; j <= 20; ++j)
      for (int k = -20; k <= 20; ++k) {
        double v = 1e30;
        for (const auto& [c, r] : balls)
          v = std::min(v, length(Vec3{double(i), double(j), double(k)} - c) - r);
        if (std::abs(v) > 4) continue;
        band.ijk.push_back({i, j, k});
        band.values.push_back(static_cast<float>(v));
      }
  return band;
}

int insideVoxels(const SurfaceBand& b, Vec3 c, double r) {
  int n = 0;
  for (size_t i = 0; i < b.ijk.size(); ++i)
    if (b.values[i] < 0 &&
        length(Vec3{double(b.ijk[i][0]), double(b.ijk[i][1]), double(b.ijk[i][2])} - c) <= r + 1)
      ++n;
  return n;
}

TEST(Specks, PiecesThinnerThanAVoxelGoOthersStay) {
  // A body (radius 8, its deep inside not in the band), a piece of one voxel with a third
  // of a voxel of material about it, and a ball of radius 1.5 (inside voxels a voxel deep).
  const Vec3 body{0, 0, 0}, speck{20, 0.1, 0.2}, ball{30, 0, 0};
  SurfaceBand b = spheres({{body, 8}, {speck, 0.3}, {ball, 1.5}});
  const int bodyInside = insideVoxels(b, body, 8), ballInside = insideVoxels(b, ball, 1.5);
  ASSERT_EQ(insideVoxels(b, speck, 0.3), 1);
  ASSERT_GT(ballInside, 8);  // not a speck by size either: 19 voxels
  EXPECT_EQ(removeSpecks(b), 1u);
  EXPECT_EQ(insideVoxels(b, speck, 0.3), 0);
  EXPECT_EQ(insideVoxels(b, body, 8), bodyInside);
  EXPECT_EQ(insideVoxels(b, ball, 1.5), ballInside);
  EXPECT_EQ(removeSpecks(b), 0u);  // nothing left to remove
}

TEST(Specks, AThinPieceBesideTheUnevaluatedStays) {
  // A one-voxel piece at the band's edge: a neighbour is missing, so it may be the tip of
  // something the band does not show whole.
  SurfaceBand b;
  b.voxelSize = 1;
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j)
      for (int k = -1; k <= 1; ++k)
        if (!(i == 1 && j == 0 && k == 0)) {  // (1, 0, 0) not in the band
          b.ijk.push_back({i, j, k});
          b.values.push_back(i == 0 && j == 0 && k == 0 ? -0.2f : 0.8f);
        }
  EXPECT_EQ(removeSpecks(b), 0u);
}

TEST(Specks, AThinPlateOfManyVoxelsStays) {
  // A sheet one voxel thick and 20 wide, a fifth of a voxel deep everywhere: thin, but far
  // more than a speck's voxels. Searches from its voxels give up one after another; none
  // may then take a few of its voxels for a speck.
  SurfaceBand b;
  b.voxelSize = 1;
  for (int i = -12; i <= 12; ++i)
    for (int j = -2; j <= 2; ++j)
      for (int k = -12; k <= 12; ++k) {
        const bool sheet = j == 0 && std::abs(i) < 10 && std::abs(k) < 10;
        b.ijk.push_back({i, j, k});
        b.values.push_back(sheet ? -0.2f : 0.5f + std::abs(j));
      }
  SurfaceBand before = b;
  EXPECT_EQ(removeSpecks(b), 0u);
  EXPECT_EQ(b.values, before.values);
}

/// A ball of radius 10 with a spherical cavity of radius 5 at its centre, and `mouth`
/// voxels of tunnel from the cavity out along +x (0: sealed), as a band and a sign lattice.
std::pair<SurfaceBand, SignLattice> hollowBall(double mouth) {
  SurfaceBand band;
  band.voxelSize = 1;
  band.halfWidth = 3;
  SignLattice L;
  L.lo = {-14, -14, -14};
  L.n = {29, 29, 29};
  L.inside.assign(29 * 29 * 29, SignLattice::kOutside);
  for (int i = -14; i <= 14; ++i)
    for (int j = -14; j <= 14; ++j)
      for (int k = -14; k <= 14; ++k) {
        const Vec3 p{double(i), double(j), double(k)};
        double v = std::max(length(p) - 10, 5 - length(p));  // shell between radii 5 and 10
        if (mouth > 0 && i > 0) v = std::max(v, mouth - std::hypot(double(j), double(k)));
        L.inside[L.index(i, j, k)] = v < 0 ? SignLattice::kInside : SignLattice::kOutside;
        if (std::abs(v) > 3) continue;
        band.ijk.push_back({i, j, k});
        band.values.push_back(static_cast<float>(v));
      }
  return {band, L};
}

size_t positiveNear(const SurfaceBand& b, double r) {
  size_t n = 0;
  for (size_t i = 0; i < b.ijk.size(); ++i)
    if (b.values[i] > 0 &&
        length(Vec3{double(b.ijk[i][0]), double(b.ijk[i][1]), double(b.ijk[i][2])}) < r)
      ++n;
  return n;
}

TEST(Pockets, ASealedCavityIsFilledAnOpenOneStays) {
  auto [sealed, L] = hollowBall(0);
  ASSERT_GT(positiveNear(sealed, 5), 0u);
  const size_t turned = fillPockets(sealed, L);
  EXPECT_EQ(turned, positiveNear(hollowBall(0).first, 5));
  EXPECT_EQ(positiveNear(sealed, 5), 0u);
  // Outside the ball nothing changes.
  size_t outer = 0;
  for (size_t i = 0; i < sealed.ijk.size(); ++i)
    if (sealed.values[i] > 0) ++outer;
  EXPECT_GT(outer, 0u);

  auto [open, L2] = hollowBall(2.5);  // a tunnel of radius 2.5 voxels to the outside
  const size_t before = positiveNear(open, 5);
  EXPECT_EQ(fillPockets(open, L2), 0u);
  EXPECT_EQ(positiveNear(open, 5), before);
}

}  // namespace
}  // namespace charmix
