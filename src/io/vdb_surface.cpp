#include "io/vdb_surface.h"

#include <unistd.h>

#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetTracker.h>
#include <openvdb/tools/SignedFloodFill.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>

#include "core/errors.h"
#include "io/file_bytes.h"
#include "io/vdb_file_check.h"
#include "io/vdb_file_id.h"
#include "core/version.h"

namespace charmix {

void writeSurface(const std::string& path, const SurfaceBand& band,
                  const std::vector<std::pair<std::string, std::string>>& metadata,
                  SurfaceMesh* mesh, const SurfaceColours& colours) {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
  const float bg = static_cast<float>(band.halfWidth * band.voxelSize);
  auto raw = openvdb::FloatGrid::create(bg);
  raw->setTransform(openvdb::math::Transform::createLinearTransform(band.voxelSize));
  raw->setGridClass(openvdb::GRID_LEVEL_SET);
  {
    auto acc = raw->getAccessor();
    for (size_t i = 0; i < band.ijk.size(); ++i)
      acc.setValue(openvdb::Coord(band.ijk[i][0], band.ijk[i][1], band.ijk[i][2]),
                   std::max(-bg, std::min(bg, band.values[i])));
  }
  openvdb::tools::signedFloodFill(raw->tree());
  // The union of lerped fields is no distance field away from its zero set: renormalise
  // by reinitialisation, which keeps the zero crossing (a rebuild through a mesh moved it
  // by up to a voxel on thin parts, measured on horse/cow).
  openvdb::FloatGrid::Ptr grid = raw;
  {
    openvdb::tools::LevelSetTracker<openvdb::FloatGrid> tracker(*grid);
    tracker.normalize();
  }
  grid->setName("surface");
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  for (const auto& [k, v] : metadata) grid->insertMeta(k, openvdb::StringMetadata(v));
  grid->insertMeta("charmix_version", openvdb::StringMetadata(kVersion));

  if (mesh) {
    std::vector<openvdb::Vec3s> points;
    std::vector<openvdb::Vec3I> tris;
    std::vector<openvdb::Vec4I> quads;
    openvdb::tools::volumeToMesh(*grid, points, tris, quads, 0.0, 0.0);
    mesh->positions.clear();
    mesh->triangles.clear();
    for (const auto& p : points) mesh->positions.push_back({p.x(), p.y(), p.z()});
    // OpenVDB's polygons wind clockwise seen from outside; flip to counter-clockwise.
    for (const auto& t : tris) mesh->triangles.push_back({int(t[2]), int(t[1]), int(t[0])});
    for (const auto& q : quads) {
      mesh->triangles.push_back({int(q[2]), int(q[1]), int(q[0])});
      mesh->triangles.push_back({int(q[3]), int(q[2]), int(q[0])});
    }
  }

  openvdb::GridPtrVec grids{grid};
  if (colours) {
    const float reach = static_cast<float>(kColourReachVoxels * band.voxelSize);
    std::vector<openvdb::Coord> at;
    std::vector<Vec3> points;
    for (auto it = grid->cbeginValueOn(); it; ++it)
      if (std::abs(*it) <= reach) {
        at.push_back(it.getCoord());
        points.push_back(Vec3{double(at.back().x()), double(at.back().y()), double(at.back().z())} * band.voxelSize);
      }
    std::vector<Vec3> rgb;
    colours(points, rgb);
    auto albedo = openvdb::Vec3SGrid::create(openvdb::Vec3s(0, 0, 0));
    albedo->setTransform(grid->transform().copy());
    albedo->setName("albedo");
    albedo->setGridClass(openvdb::GRID_UNKNOWN);
    albedo->setVectorType(openvdb::VEC_INVARIANT);
    auto acc = albedo->getAccessor();
    for (size_t i = 0; i < at.size() && i < rgb.size(); ++i)
      acc.setValue(at[i], openvdb::Vec3s(float(rgb[i].x), float(rgb[i].y), float(rgb[i].z)));
    albedo->insertMeta("colour_space", openvdb::StringMetadata("linear"));
    albedo->insertMeta("charmix_version", openvdb::StringMetadata(kVersion));
    grids.push_back(albedo);
  }

  AtomicFile out(path);
  try {
    openvdb::io::File file(out.tempPath());
    file.setCompression(openvdb::io::COMPRESS_BLOSC | openvdb::io::COMPRESS_ACTIVE_MASK);
    file.write(grids);
    file.close();
  } catch (const std::exception& e) {
    throw IoError(path, std::string("cannot write: ") + e.what());
  }
  stampVdbFileId(out.tempPath(), path);  // same grids, same bytes
  verifyWrittenVdb(out.tempPath(), path);
  out.commit();
}

}  // namespace charmix
