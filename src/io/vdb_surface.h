/// @file vdb_surface.h
/// @brief The blended surface as an OpenVDB level set (`GRID_LEVEL_SET`, grid `surface`)
/// and its mesh. OpenVDB stays behind this header.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/math.h"

namespace charmix {

struct SurfaceBand {
  double voxelSize = 0;                 ///< world units; the lattice is world-aligned at 0
  std::vector<std::array<int, 3>> ijk;  ///< voxel = ijk * voxelSize in world
  std::vector<float> values;            ///< signed field, world units, negative inside
  int halfWidth = 3;                    ///< narrow band of the written level set, voxels
  /// Appends another band's voxels (slabs evaluated in parallel, gathered in order).
  void append(const SurfaceBand& other) {
    ijk.insert(ijk.end(), other.ijk.begin(), other.ijk.end());
    values.insert(values.end(), other.values.begin(), other.values.end());
  }
};

struct SurfaceMesh {
  std::vector<Vec3> positions;                ///< world
  std::vector<std::array<int, 3>> triangles;  ///< quads split in two
};

/// Renormalises the band into a distance narrow band (reinitialisation that keeps the
/// zero crossing), writes it atomically as grid `surface` with `metadata` (string pairs), and
/// returns its mesh when `mesh` is non-null. @throws IoError.
void writeSurface(const std::string& path, const SurfaceBand& band,
                  const std::vector<std::pair<std::string, std::string>>& metadata,
                  SurfaceMesh* mesh);

}  // namespace charmix
