/// @file specks.h
/// @brief Solid pieces too small for the output lattice, removed from a blended band.
#pragma once

#include <cstddef>
#include <array>

#include "io/vdb_surface.h"

namespace charmix {

/// The most inside voxels a speck has.
inline constexpr int kSpeckVoxels = 8;

/// Removes (makes positive) every solid piece of at most kSpeckVoxels inside voxels, each
/// within half a voxel of the surface: the lattice cannot hold a piece thinner than a
/// voxel (a sub-voxel ear or horn tip cut off by the resampling, a sliver where two parts
/// graze); it meshes into a speck of ~1/100 voxel^3 that comes and goes from frame to
/// frame. A piece is kept when a neighbour of its voxels is not in the band (it may be the
/// unevaluated deep inside of something larger). Returns how many pieces were removed.
size_t removeSpecks(SurfaceBand& band);

}  // namespace charmix
