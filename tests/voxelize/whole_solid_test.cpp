// Parts grown within the whole solid (voxelize/whole_solid.h), on boxes whose distances
// are known: a crack between two parts closes, nothing grows out of the character, and a
// feature thinner than a voxel that only the part holds is kept.
#include <gtest/gtest.h>

#include <algorithm>

#include "io/vdb_parts.h"
#include "testkit/procedural_mesh.h"
#include "voxelize/part_mesh.h"
#include "voxelize/voxelize.h"
#include "voxelize/whole_solid.h"

namespace charmix {
namespace {

using testing::boxMesh;

constexpr double kH = 0.05;  // voxel size

PartMesh closedBox(Vec3 lo, Vec3 hi) {
  PartMesh m;
  boxMesh(lo, hi, &m.positions, &m.triangles);
  m.patchTriangles = static_cast<int>(m.triangles.size());
  return m;
}

/// A part in world space (a bone at the origin with the identity frame).
PartBand band(const char* name, int index, const PartMesh& mesh) {
  Bone b;
  b.name = name;
  for (const Vec3& p : mesh.positions) b.part.extend(p);
  return voxelizePartMesh(b, index, mesh, kH, VoxelizeSettings{});
}

struct CrackedBox {
  // The character: the box [-1, 1]^3. Its two parts stop 0.1 short of x = 0 on either
  // side, as capped patches do: a crack of 4 voxels through the middle.
  std::vector<Vec3> wholePos;
  std::vector<std::array<int, 3>> wholeTris;
  std::vector<PartBand> parts;
  CrackedBox() {
    boxMesh({-1, -1, -1}, {1, 1, 1}, &wholePos, &wholeTris);
    parts.push_back(band("left", 0, closedBox({-1, -1, -1}, {-0.1, 1, 1})));
    parts.push_back(band("right", 1, closedBox({0.1, -1, -1}, {1, 1, 1})));
  }
  double unionAt(const PartFieldSet& f, Vec3 p) const {
    double v = 1e30;
    for (int i = 0; i < static_cast<int>(f.parts().size()); ++i) v = std::min(v, f.sampleLocal(i, p));
    return v;
  }
};

TEST(WholeSolid, ReadsTheSignedDistanceOfTheClosedMesh) {
  CrackedBox c;
  WholeSolid whole(c.wholePos, c.wholeTris, kH, 6);
  EXPECT_NEAR(whole.at({0, 0, 0.9}), -0.1, 0.01);
  EXPECT_NEAR(whole.at({0.5, 1.1, 0}), 0.1, 0.01);
  EXPECT_LT(whole.at({0, 0, 0}), 0);  // deep inside: beyond the band, still inside
  EXPECT_GT(whole.at({3, 0, 0}), 0);
}

TEST(WholeSolid, GrownPartsCloseACrackAndStayInside) {
  CrackedBox c;
  const PartFieldSet before = PartFieldSet::fromBands(c.parts, PartsFileInfo{});
  // The crack is open: its middle is outside both parts, at its half-width.
  EXPECT_NEAR(c.unionAt(before, {0, 0, 0}), 0.1, 0.01);
  EXPECT_NEAR(c.unionAt(before, {0, 0.5, 0.9}), 0.1, 0.01);

  WholeSolid whole(c.wholePos, c.wholeTris, kH, kPartOverlapVoxels + 3);
  for (PartBand& b : c.parts) growWithinWhole(b, whole, Mat4{}, kPartOverlapVoxels * kH);
  const PartFieldSet after = PartFieldSet::fromBands(c.parts, PartsFileInfo{});
  // Closed: the crack is inside the union, and near the character's surface (closer
  // than the growth less the crack's half-width) the union reads its own distance.
  EXPECT_LT(c.unionAt(after, {0, 0, 0}), 0);
  EXPECT_NEAR(c.unionAt(after, {0, 0.5, 0.9}), -0.05, 0.01);
  EXPECT_NEAR(c.unionAt(after, {0, 0.5, 0.97}), -0.03, 0.01);
  EXPECT_NEAR(c.unionAt(after, {0, -0.98, 0.3}), -0.02, 0.01);
  // Nothing beyond the character: above the crack, the distance to the whole box.
  EXPECT_NEAR(c.unionAt(after, {0, 0, 1.1}), 0.1, 0.01);
  EXPECT_NEAR(c.unionAt(after, {0, 1.2, 0}), 0.2, 0.01);
  // Away from the crack each part is what it was.
  EXPECT_NEAR(after.sampleLocal(0, {-0.5, 0, 0.9}), before.sampleLocal(0, {-0.5, 0, 0.9}), 1e-3);
  EXPECT_NEAR(after.sampleLocal(1, {1.1, 0.3, 0}), before.sampleLocal(1, {1.1, 0.3, 0}), 1e-3);
}

TEST(WholeSolid, APartKeepsWhatTheWholeGridCannotHold) {
  // A fin 0.4 voxels thick standing out of the box: the part's own field holds it (its
  // grid is aligned to it), the whole's grid, built on the box alone, has none of it.
  CrackedBox c;
  std::vector<PartBand> f;
  f.push_back(band("fin", 2, closedBox({0.4, 1.0, -0.01}, {0.6, 1.5, 0.01})));
  const PartFieldSet before = PartFieldSet::fromBands(f, PartsFileInfo{});
  WholeSolid whole(c.wholePos, c.wholeTris, kH, kPartOverlapVoxels + 3);
  ASSERT_GT(whole.at({0.5, 1.25, 0}), 0.2);
  growWithinWhole(f[0], whole, Mat4{}, kPartOverlapVoxels * kH);
  const PartFieldSet after = PartFieldSet::fromBands(f, PartsFileInfo{});
  for (double y : {1.1, 1.25, 1.4})
    EXPECT_NEAR(after.sampleLocal(0, {0.5, y, 0}), before.sampleLocal(0, {0.5, y, 0}), 1e-3) << y;
}

}  // namespace
}  // namespace charmix
