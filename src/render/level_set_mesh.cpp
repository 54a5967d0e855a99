#include "render/level_set_mesh.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/VolumeToMesh.h>

#include "core/errors.h"
#include "io/vdb_file_check.h"

namespace charmix {

RenderMesh meshLevelSet(const std::string& path) {
  openvdb::initialize();
  checkVdbFile(path);
  openvdb::GridPtrVecPtr grids;
  try {
    // Not delayed: every leaf is read here, where a failure is an error, rather than on
    // first access inside the mesher's worker threads (see vdb_file_check.h).
    openvdb::io::File file(path);
    file.open(/*delayLoad=*/false);
    grids = file.getGrids();
    file.close();
  } catch (const std::exception& e) {
    throw InputError(path, "", std::string("cannot read as OpenVDB: ") + e.what());
  }
  // The blend stage names its output grid `surface`; otherwise take the first level set.
  openvdb::FloatGrid::Ptr grid;
  for (const auto& g : *grids)
    if (g->getName() == "surface") grid = openvdb::gridPtrCast<openvdb::FloatGrid>(g);
  if (!grid)
    for (const auto& g : *grids)
      if (g->getGridClass() == openvdb::GRID_LEVEL_SET &&
          (grid = openvdb::gridPtrCast<openvdb::FloatGrid>(g)))
        break;
  if (!grid) throw InputError(path, "grid surface", "no float level-set grid in the file");
  const std::string field = "grid " + grid->getName();
  if (grid->activeVoxelCount() == 0) throw InputError(path, field, "level set is empty");

  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> tris;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(*grid, points, tris, quads, 0.0, 0.0);
  if (tris.empty() && quads.empty())
    throw InputError(path, field, "level set has no zero crossing (no surface)");

  RenderMesh mesh;
  mesh.positions.reserve(points.size());
  for (const auto& p : points) mesh.positions.push_back({p.x(), p.y(), p.z()});
  mesh.triangles.reserve(tris.size() + 2 * quads.size());
  for (const auto& t : tris) mesh.triangles.push_back({int(t[0]), int(t[1]), int(t[2])});
  for (const auto& q : quads) {
    mesh.triangles.push_back({int(q[0]), int(q[1]), int(q[2])});
    mesh.triangles.push_back({int(q[0]), int(q[2]), int(q[3])});
  }
  // volumeToMesh's winding depends on the sign convention; make the enclosed volume
  // positive so faces wind counter-clockwise seen from outside and normals point out.
  double volume = 0;
  for (const auto& t : mesh.triangles) {
    const auto &a = mesh.positions[t[0]], &b = mesh.positions[t[1]], &c = mesh.positions[t[2]];
    volume += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
              a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  if (volume < 0)
    for (auto& t : mesh.triangles) std::swap(t[1], t[2]);

  for (const auto& g : *grids) {
    if (g->getName() != "partid") continue;
    auto labels = openvdb::gridPtrCast<openvdb::Int32Grid>(g);
    if (!labels) throw InputError(path, "grid partid", "expected an Int32 grid of part indices");
    auto acc = labels->getConstAccessor();
    const openvdb::math::Transform& xf = labels->transform();
    mesh.labels.reserve(mesh.positions.size());
    for (const auto& p : mesh.positions) {
      openvdb::Vec3d ijk = xf.worldToIndex(openvdb::Vec3d(p[0], p[1], p[2]));
      mesh.labels.push_back(acc.getValue(openvdb::Coord::round(ijk)));
    }
  }
  // The blend's colour grid, read trilinearly at each vertex (it covers every cell the
  // surface crosses).
  for (const auto& g : *grids) {
    if (g->getName() != "albedo") continue;
    auto albedo = openvdb::gridPtrCast<openvdb::Vec3SGrid>(g);
    if (!albedo) throw InputError(path, "grid albedo", "expected a Vec3f grid of linear RGB colours");
    openvdb::tools::GridSampler<openvdb::Vec3SGrid, openvdb::tools::BoxSampler> sample(*albedo);
    mesh.colors.reserve(mesh.positions.size());
    for (const auto& p : mesh.positions) {
      const openvdb::Vec3s c = sample.wsSample(openvdb::Vec3d(p[0], p[1], p[2]));
      mesh.colors.push_back({c.x(), c.y(), c.z()});
    }
  }
  return mesh;
}

}  // namespace charmix
