#include "vdb_fixtures.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetSphere.h>

namespace charmix::testing {

void writeLevelSetSphere(const std::string& path, Vec3 c, double radius, double voxelSize,
                         const std::string& gridName) {
  openvdb::initialize();
  auto grid = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(
      float(radius), openvdb::Vec3f(float(c.x), float(c.y), float(c.z)), float(voxelSize));
  grid->setName(gridName);
  openvdb::io::File(path).write({grid});
}

void writeLabelledLevelSetSphere(const std::string& path, Vec3 c, double radius,
                                 double voxelSize) {
  openvdb::initialize();
  auto grid = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(
      float(radius), openvdb::Vec3f(float(c.x), float(c.y), float(c.z)), float(voxelSize));
  grid->setName("surface");
  auto labels = openvdb::Int32Grid::create(-1);
  labels->setName("partid");
  labels->setTransform(grid->transform().copy());
  auto acc = labels->getAccessor();
  for (auto it = grid->cbeginValueOn(); it; ++it) {
    openvdb::Vec3d w = grid->indexToWorld(it.getCoord());
    acc.setValue(it.getCoord(), w.x() < c.x ? 0 : 1);
  }
  openvdb::io::File(path).write({grid, labels});
}

void writeEmptyLevelSet(const std::string& path) {
  openvdb::initialize();
  auto grid = openvdb::FloatGrid::create(3.f);
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  grid->setName("surface");
  openvdb::io::File(path).write({grid});
}

void writeFogVolume(const std::string& path) {
  openvdb::initialize();
  auto grid = openvdb::FloatGrid::create(0.f);
  grid->setGridClass(openvdb::GRID_FOG_VOLUME);
  grid->setName("density");
  grid->tree().setValue(openvdb::Coord(1, 2, 3), 1.f);
  openvdb::io::File(path).write({grid});
}

}  // namespace charmix::testing
