/// @file specks.h
/// @brief Solid pieces too small for the output lattice, removed from a blended band.
#pragma once

#include <cstddef>
#include <array>
#include <cstdint>
#include <vector>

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

/// Which voxels of a box of the output lattice lie inside the blended solid, one byte each
/// (kInside or kOutside). The box's faces must lie outside the solid.
struct SignLattice {
  static constexpr uint8_t kOutside = 0, kInside = 1;
  std::array<int, 3> lo{0, 0, 0};  ///< first voxel, lattice coordinates
  std::array<int, 3> n{0, 0, 0};   ///< voxels per axis
  std::vector<uint8_t> inside;
  size_t index(int i, int j, int k) const {
    return (size_t(i - lo[0]) * n[1] + (j - lo[1])) * n[2] + (k - lo[2]);
  }
};

/// Fills sealed inner pockets: the outside voxels that no 6-connected path of outside
/// voxels joins to the box's faces become inside, and the band's values there are made
/// negative, so the level set bounds the solid and not the union of the parts' capped
/// shells (two parts whose caps cross enclose a wedge of nothing). A cavity that opens to
/// the outside through a channel at some step of t stays open there: the enclosed volume
/// then steps by the cavity's, though the surface seen from outside barely changes.
/// Returns the band voxels turned.
size_t fillPockets(SurfaceBand& band, SignLattice& lattice);

}  // namespace charmix
