/// @file voxelize.h
/// @brief The voxelize stage (paper §4, §7): one signed distance field per bone with
/// geometry, in that bone's rest frame, written to `parts.vdb` (io/vdb_parts.h).
///
/// Each part's patch is closed into a solid (part_mesh.h). Distances are exact (BVH)
/// within `exactBand` voxels of the closed surface; the sign comes from the generalised
/// winding number of the closed patch, which stays right through holes, on several shells
/// and on interpenetrating pieces, where a flood fill from outside silently leaks.
/// Closest-triangle propagation extends the field `extension` voxels inside and out.
#pragma once

#include <string>

#include "core/voxel_budget.h"

#include "core/skeleton.h"
#include "io/vdb_parts.h"
#include "voxelize/part_mesh.h"

namespace charmix {

struct VoxelizeSettings {
  std::string rigPath;     ///< DIR/rig.json from charmix-segment
  std::string outputPath;  ///< parts.vdb
  int resolution = 128;    ///< voxels across the character's largest rest extent, 32-512
  int exactBand = 3;       ///< voxels of exact distance about each part surface
  /// Voxels of extension beyond the exact band: at least `minExtension`, and a quarter
  /// of the part's largest extent, at most `maxExtension`.
  int minExtension = 6, maxExtension = 32;
  /// Refuse (InputError) when the parts' dense blocks would hold more voxels than this.
  double voxelBudget = kDefaultVoxelBudget;
  bool force = false;
};

struct VoxelizeResult {
  int grids = 0;               ///< parts with geometry
  int partsWithoutGeometry = 0;
  int cappedLoops = 0;         ///< boundary loops closed over all parts
  double voxelSize = 0;        ///< world units
  size_t memoryBytes = 0;      ///< of all grids
  double seconds = 0;
};

/// The field of one closed part (world positions) in `bone`'s rest frame at voxel size
/// `h`: exact band, winding-number sign, extension (the stage's per-part step; the blend
/// stage's `revoxelize` mode calls it on posed parts carried back into the rest frame).
PartBand voxelizePartMesh(const Bone& bone, int boneIndex, const PartMesh& mesh, double h,
                          const VoxelizeSettings& settings);

/// Runs the stage. @throws InputError (bad rig.json / mesh), ConfigError, IoError.
VoxelizeResult runVoxelize(const VoxelizeSettings& settings);

}  // namespace charmix
