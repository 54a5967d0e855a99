/// @file blend.h
/// @brief The blend stage (paper §7): rig-aware interpolation of the two characters' part
/// SDFs around the posed unified skeleton, union by min, written as a level set and a mesh.
///
/// For a world point x and unified bone k posed by P_k: p = P_k^-1 x in k's frame; bounding
/// -box mapping (§7.1) takes p from k's lerped box into the source and target part boxes,
/// p_s = c_s + (p - c_k) * e_s / e_k; the part fields are sampled there, scaled into the
/// unified bone's units by |e_k| / |e_s|, and lerped (§7.2).
/// A virtual bone samples its one part through its shrinking box (no lerp: the box's
/// collapse is what makes the part vanish); a pair whose one side has no geometry does the
/// same. V(x) = min_k v_k(x).
///
/// Deformed parts (§7.3): mode `rigid` moves each part rigidly with its bone (sampling the
/// rest-pose part fields in the posed bone frame); `revoxelize` voxelizes each side's
/// skinned parts again for the frame; `advect` keeps the rest fields and moves the query
/// points by each part's skinning displacement (blend/deformed_parts.h).
/// Optional smooth union: V = smooth-min over bones of radius k (off by default).
///
/// Colour: a mesh vertex takes, from the unified bone of the minimum, the lerp with the
/// same weight of the source's and the target's base colour at its box-mapped points
/// (blend/part_colours.h), in linear light; a one-sided bone takes its one side's.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/math.h"

namespace charmix {

struct BlendSettings {
  std::string posePath;
  double t = -1;               ///< <0: the unified skeleton's own t
  std::string sourceParts, targetParts;  ///< empty: parts.vdb beside each rig.json
  std::string outputPath;      ///< frame.vdb
  std::string meshPath;        ///< optional .ply
  std::string mode = "revoxelize";
  double voxelSize = 0;        ///< world units; 0: lerp of the two parts' voxel sizes
  double smoothUnion = 0;      ///< smooth-min radius at joints, output voxels; 0: hard min
  double voxelBudget = 1073741824.0;  ///< max dense-equivalent lattice voxels (core/voxel_budget.h)
  /// Keep solid pieces smaller than the lattice can hold (blend/specks.h).
  bool keepSpecks = false;
  /// Keep sealed inner pockets (blend/specks.h fillPockets); filled by default.
  bool keepPockets = false;
  /// Give the mesh's vertices the characters' base colours (blend/part_colours.h), lerped
  /// with the distance's weights; false: part colours, as before colours were read.
  bool colours = true;
  /// With colours, also write the frame's grid `albedo` (io/vdb_surface.h) beside the level set.
  bool colourGrid = true;
  bool force = false;
};

struct BlendResult {
  double t = 0, voxelSize = 0, seconds = 0;
  size_t evaluated = 0, bandVoxels = 0, meshTriangles = 0;
  size_t specks = 0;  ///< solid pieces removed as smaller than the lattice holds
  size_t pocketVoxels = 0;  ///< band voxels of sealed inner pockets, filled
  std::vector<std::string> warnings;  ///< from reading the characters' colours
};

/// The blended field V(x) of one frame, loaded from the settings' files.
class BlendField {
 public:
  /// @throws InputError, UnsupportedError, ConfigError.
  explicit BlendField(const BlendSettings& settings);
  ~BlendField();
  /// V at a world point, world units (negative inside); `bone` receives the unified bone
  /// of the minimum.
  double value(Vec3 world, int* bone = nullptr) const;
  double t() const;
  double voxelSize() const;  ///< of the output lattice
  /// Where the colour of world point `world` comes from: the unified bone of the minimum,
  /// its box-mapped points in the source and target parts (bone-local, rest frame, before
  /// any advection), and the target's weight. A side the bone lacks has part -1.
  struct Mapped {
    int bone = -1;
    std::string sourceBone, targetBone;  ///< the parts' bone names; empty when absent
    Vec3 source, target;
    double weightTarget = 0;
  };
  Mapped mapped(Vec3 world) const;
  struct Impl;
  const Impl* impl() const { return impl_.get(); }

 private:
  std::unique_ptr<Impl> impl_;
};

/// @throws InputError, UnsupportedError, ConfigError, IoError.
BlendResult runBlend(const BlendSettings& settings);

}  // namespace charmix
