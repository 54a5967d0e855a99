/// @file vdb_surface.h
/// @brief The blended surface as an OpenVDB level set (`GRID_LEVEL_SET`, grid `surface`)
/// and its mesh. OpenVDB stays behind this header.
#pragma once

#include <array>
#include <functional>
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

/// Colours (linear RGB) of world points, all at once (`out` resized to `points`).
using SurfaceColours = std::function<void(const std::vector<Vec3>& points, std::vector<Vec3>& out)>;

/// Voxels within this many voxels of the zero crossing get a colour: every corner of
/// every cell the surface crosses, so a trilinear read anywhere on it sees colours only.
inline constexpr double kColourReachVoxels = 1.7320508075688772;

/// Renormalises the band into a distance narrow band (reinitialisation that keeps the
/// zero crossing), writes it atomically as grid `surface` with `metadata` (string pairs), and
/// returns its mesh when `mesh` is non-null. With `colours`, also grid `albedo` (Vec3f,
/// linear RGB, background 0) at the level set's voxels within kColourReachVoxels of its
/// zero crossing. @throws IoError.
void writeSurface(const std::string& path, const SurfaceBand& band,
                  const std::vector<std::pair<std::string, std::string>>& metadata,
                  SurfaceMesh* mesh, const SurfaceColours& colours = {});

}  // namespace charmix
