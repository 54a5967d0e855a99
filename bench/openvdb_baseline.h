/// @file openvdb_baseline.h
/// @brief The voxelize baseline the benchmarks compare against: plain OpenVDB
/// meshToLevelSet of each bone's patch in its bone frame (no closing of the patch, no
/// robust sign, a 3-voxel band), on the same rig.json and rest mesh charmix-voxelize reads.
#pragma once

#include <string>

namespace charmix {

struct OpenVdbBaseline {
  double seconds = 0;  ///< wall time of the conversions (reading the inputs excluded)
  int grids = 0;       ///< patches converted
};

/// Converts every bone's patch of `rigPath`'s rest mesh at `resolution` voxels across the
/// character's largest rest extent (the voxel size charmix-voxelize uses). Nothing is
/// written. @throws InputError when the rig or its mesh cannot be read.
OpenVdbBaseline openvdbPartsBaseline(const std::string& rigPath, int resolution);

}  // namespace charmix
