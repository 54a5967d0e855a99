/// @file eval_surface.h
/// @brief A surface to measure, loaded from a mesh (`.ply`) or a level set (`.vdb`, the
/// zero crossing of grid `surface` or of the first level-set grid). OpenVDB stays in the
/// `.cpp`.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/math.h"

namespace charmix {

struct EvalSurface {
  std::string file;                           ///< where it came from, for messages
  std::vector<Vec3> positions;                ///< #V, world units
  std::vector<std::array<int, 3>> triangles;  ///< #F, index triples into positions
  /// World units per voxel of the level set it came from; 0 for a mesh.
  double voxelSize = 0;
};

/// Loads by extension: `.ply` (readPly) or `.vdb` (meshed at its zero crossing, with the
/// grid's voxel size). @throws InputError naming the file and the field (vertex, face,
/// grid) when it cannot be read, has no triangles or holds non-finite positions.
EvalSurface loadEvalSurface(const std::string& path);

}  // namespace charmix
