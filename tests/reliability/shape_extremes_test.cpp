// Valid but extreme characters through every stage (segment to render), each blended with
// itself at t = 0.5: one bone, 300 bones, a part of zero-area triangles, zero-length
// bones, and characters 1e-3 and 1e4 units tall. Each must succeed, and the blended
// surface must reproduce the character's rest extent (blending a character with itself
// is the identity), to within two blend voxels.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "io/ply.h"
#include "io/rig_json.h"
#include "reliability/reliability_kit.h"
#include "testkit/temp_dir.h"

namespace charmix {
namespace {

namespace fs = std::filesystem;
using testing::ProcCharacter;
using testing::TempDir;

struct Shape {
  std::string name;
  ProcCharacter character;
  double height = 0;  ///< expected Y extent of the blend; 0: the rest mesh's
};

ProcCharacter zeroLengthBones() {
  // j1_dup sits exactly on j1 (as RigNet's root_dup_* do) with j2 below it, and a leaf
  // end joint sits on j2's head (as glTF end joints often do).
  ProcCharacter c = testing::threeJointChain();
  const Trs here{{0, 0, 0}, {}, {1, 1, 1}}, up{{0, 1, 0}, {}, {1, 1, 1}};
  c.joints = {c.joints[0], c.joints[1], {"j1_dup", 1, here}, {"j2", 2, up}, {"j2_end", 3, here}};
  c.parts[2].joint = 3;
  return c;
}

ProcCharacter zeroAreaPart() {
  ProcCharacter c = testing::threeJointChain();
  c.parts[2].radius = 0;  // j2's part: a box collapsed onto a segment, every triangle zero-area
  return c;
}

/// A body with `n - 1` rods radiating from it (Fibonacci-sphere directions), each its own
/// bone: `n` bones, every part at least three blend voxels thick at resolution 32. (A
/// 300-bone chain at that resolution would give parts far thinner than a voxel, which no
/// per-part level set can hold: see docs/reliability.md.)
ProcCharacter star(int n, double reach) {
  ProcCharacter c;
  c.joints.push_back({"body", -1, Trs{{0, 0, 0}, {}, {1, 1, 1}}});
  c.parts.push_back({{0, -0.3 * reach, 0}, {0, 0.3 * reach, 0}, 0.3 * reach, 0, 0});
  const double golden = M_PI * (3 - std::sqrt(5.0));
  for (int i = 1; i < n; ++i) {
    const double y = 1 - 2 * (i - 0.5) / (n - 1), r = std::sqrt(1 - y * y), a = golden * i;
    const Vec3 d{r * std::cos(a), y, r * std::sin(a)};
    c.joints.push_back({"rod_" + std::to_string(i), 0, Trs{d * (0.25 * reach), {}, {1, 1, 1}}});
    c.parts.push_back({d * (0.25 * reach), d * reach, 0.1 * reach, i, 0});
  }
  return c;
}

std::vector<Shape> shapes() {
  return {{"one_bone", testing::jointChain(1, 1.0)},
          {"bones_300", star(300, 1.0)},
          // The collapsed part has no volume, so the surface ends where j1's part does.
          {"zero_area_triangles", zeroAreaPart(), 2.0},
          {"zero_length_bones", zeroLengthBones()},
          {"height_1e-3", testing::scaled(testing::threeJointChain(), 1e-3 / 2.6)},
          {"height_1e4", testing::scaled(testing::threeJointChain(), 1e4 / 2.6)}};
}

class ShapeExtremes : public ::testing::TestWithParam<Shape> {};

TEST_P(ShapeExtremes, EveryStageSucceedsAndKeepsTheExtent) {
  TempDir tmp;
  const std::string D = tmp.file("chain");
  std::string why;
  ASSERT_TRUE(testing::makeChain(D, GetParam().character, GetParam().character, &why)) << why;
  EXPECT_TRUE(testing::tempLeftovers(D).empty());
  ASSERT_TRUE(fs::file_size(D + "/frame.exr") > 0);

  RigFile rig = readRigJson(D + "/src/rig.json");
  PlyMesh blended = readPly(D + "/frame.ply");
  ASSERT_FALSE(blended.positions.empty());
  Box b;
  for (const Vec3& p : blended.positions) b.extend(p);
  Vec3 want = rig.bounds.extents();
  const Vec3 got = b.extents();
  if (GetParam().height > 0) want.y = GetParam().height;
  const double largest = std::max({want.x, want.y, want.z});
  // Blend voxel = the parts' voxel = largest / 32; a level set moves the surface by
  // well under a voxel, a box corner by at most one per side.
  const double tol = 2 * largest / 32;
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(got[a], want[a], tol) << "axis " << a;
  EXPECT_NEAR(b.min.y, rig.bounds.min.y, tol);
}

INSTANTIATE_TEST_SUITE_P(Shapes, ShapeExtremes, ::testing::ValuesIn(shapes()),
                         [](const ::testing::TestParamInfo<Shape>& i) {
                           std::string n = i.param.name;
                           std::replace(n.begin(), n.end(), '-', 'm');
                           return n;
                         });

}  // namespace
}  // namespace charmix
