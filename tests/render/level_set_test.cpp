// Level-set inputs: the zero crossing becomes a closed, outward-facing render mesh.
#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.h"
#include "render/render_mesh.h"
#include "testkit/temp_dir.h"
#include "vdb_fixtures.h"

namespace charmix {
namespace {

using testing::TempDir;

TEST(LevelSet, SphereMeshesOnItsZeroCrossingWithOutwardNormals) {
  TempDir dir;
  const Vec3 c{0.3, 1.2, -0.4};
  testing::writeLevelSetSphere(dir.file("s.vdb"), c, 1.0, 0.05);
  RenderMesh m = loadRenderMesh(dir.file("s.vdb"));
  ASSERT_GT(m.triangles.size(), 1000u);
  EXPECT_TRUE(m.labels.empty());
  for (size_t i = 0; i < m.positions.size(); ++i) {
    Vec3 p{m.positions[i][0], m.positions[i][1], m.positions[i][2]};
    Vec3 n{m.normals[i][0], m.normals[i][1], m.normals[i][2]};
    EXPECT_NEAR(length(p - c), 1.0, 0.01) << i;  // within a fifth of a voxel
    EXPECT_GT(dot(n, normalize(p - c)), 0.95) << i;
  }
}

TEST(LevelSet, VerticesTakeLabelsFromAPartidGrid) {
  TempDir dir;
  const Vec3 c{0, 1, 0};
  testing::writeLabelledLevelSetSphere(dir.file("s.vdb"), c, 1.0, 0.05);
  RenderMesh m = loadRenderMesh(dir.file("s.vdb"));
  ASSERT_EQ(m.labels.size(), m.positions.size());
  for (size_t i = 0; i < m.positions.size(); ++i) {
    double x = m.positions[i][0] - c.x;
    if (std::fabs(x) > 0.05) {  // off the seam
      EXPECT_EQ(m.labels[i], x < 0 ? 0 : 1) << i;
    }
  }
}

TEST(LevelSet, TakesTheFirstLevelSetWhenNoGridIsNamedSurface) {
  TempDir dir;
  testing::writeLevelSetSphere(dir.file("s.vdb"), {0, 0, 0}, 0.5, 0.05, "blended");
  EXPECT_GT(loadRenderMesh(dir.file("s.vdb")).triangles.size(), 100u);
}

TEST(LevelSet, RejectsAnEmptyLevelSetNamingFileAndGrid) {
  TempDir dir;
  testing::writeEmptyLevelSet(dir.file("empty.vdb"));
  try {
    loadRenderMesh(dir.file("empty.vdb"));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir.file("empty.vdb"));
    EXPECT_EQ(e.field(), "grid surface");
  }
}

TEST(LevelSet, RejectsAFileWithoutLevelSets) {
  TempDir dir;
  testing::writeFogVolume(dir.file("fog.vdb"));
  EXPECT_THROW(loadRenderMesh(dir.file("fog.vdb")), InputError);
}

}  // namespace
}  // namespace charmix
