/// @file whole_solid.h
/// @brief Parts that add up to the character: each part's closed patch, grown by a few
/// voxels into its neighbours but no further than the whole character's solid.
///
/// A part's patch is closed by capping its boundary loops with fans (part_mesh.h). The
/// caps of neighbouring parts seldom meet: their union leaves cracks and open pockets
/// whose walls show through the skin, 3 to 10 voxels inside it (a quadruped's shoulder
/// when the foreleg swings back; a low-poly cow at rest, a fifth of whose blended surface
/// lay that deep). Each part becomes min(d_p, max(d_p - g, d_whole)), with d_whole the
/// signed distance of the whole closed mesh: the part itself, and where it lies inside
/// the character, g voxels more of it. Cracks narrower than 2g close, since the grown
/// parts overlap and the union is the character's solid there:
/// min_p max(d_p - g, d_whole) = max(min_p d_p - g, d_whole). Keeping d_p itself in the
/// minimum keeps what the whole's grid cannot hold (a horn tip thinner than a voxel).
/// Each part stays a solid of its own, for the blend to map into its unified bone.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "core/math.h"
#include "io/vdb_parts.h"

namespace charmix {

/// Voxels by which each part grows into its neighbours (inside the character only): the
/// widest crack it closes is twice this.
constexpr double kPartOverlapVoxels = 3;

/// The whole closed mesh's signed distance (world units, negative inside), voxelized once.
class WholeSolid {
 public:
  /// @param positions world positions (the rest mesh, or the posed one)
  /// @param triangles the whole mesh; open boundaries are capped as for parts
  /// @param voxelSize world units; @param reachVoxels how far from the surface the
  ///   distance is stored (beyond it a point reads only its side)
  WholeSolid(const std::vector<Vec3>& positions, const std::vector<std::array<int, 3>>& triangles,
             double voxelSize, double reachVoxels);
  ~WholeSolid();
  WholeSolid(WholeSolid&&) noexcept;
  double at(Vec3 world) const;

 private:
  std::unique_ptr<PartFieldSet> field_;
};

/// Replaces each stored value d of `band` by min(d, max(d - overlap, whole(localToWorld(x)))),
/// x the voxel's bone-local position (and a tie-break far below a voxel, so that where
/// several grown parts meet at the whole's surface, the one nearest by its own distance
/// is the least). `localToWorld` takes the band's bone-local points to the
/// space `whole` was built in (the rest frame, or the posed bone transform).
void growWithinWhole(PartBand& band, const WholeSolid& whole, const Mat4& localToWorld, double overlap);

}  // namespace charmix
