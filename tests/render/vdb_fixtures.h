/// @file vdb_fixtures.h
/// @brief Level-set `.vdb` files for render tests, written with OpenVDB (kept out of the
/// test sources that do not need its headers).
#pragma once

#include <string>

#include "core/math.h"

namespace charmix::testing {

/// A narrow-band level-set sphere (openvdb::tools::createLevelSetSphere): `radius` and
/// `voxelSize` in world units, grid named `gridName`.
void writeLevelSetSphere(const std::string& path, Vec3 centre, double radius, double voxelSize,
                         const std::string& gridName = "surface");

/// As writeLevelSetSphere, plus an Int32 grid `partid` labelling voxels 0 where x < centre.x
/// and 1 elsewhere, over the sphere's narrow band.
void writeLabelledLevelSetSphere(const std::string& path, Vec3 centre, double radius,
                                 double voxelSize);

/// A file holding one level-set grid named `surface` with no voxels at all.
void writeEmptyLevelSet(const std::string& path);

/// A file holding one float fog volume (not a level set) named `density`.
void writeFogVolume(const std::string& path);

}  // namespace charmix::testing
