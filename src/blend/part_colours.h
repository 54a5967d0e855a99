/// @file part_colours.h
/// @brief The base colour anywhere in a part's box: the colour of the nearest point of the
/// rest part's surface, found in the bone's rest frame (where the blend samples the part's
/// field). The part's surface is its patch, as voxelize cuts it: every rest triangle that
/// touches a vertex labelled with the bone. Its colour is the character's base colour there
/// (core/base_colour.h: the texture at the interpolated texture coordinate, so a low-poly
/// textured character keeps its texture's detail, not just its vertices' colours).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/math.h"

namespace charmix {

class PartFieldSet;

class PartColours {
 public:
  /// Re-reads the character of `rigPath` with its colours (its hash checked against the
  /// rig) and indexes its patches by the parts of `parts` (by bone name).
  /// @param posed when given (the blend's revoxelize mode), the patches are the skinned
  /// ones carried back into their bones' frames (x_local = P_b^-1 x_posed), as the parts
  /// were voxelized again; otherwise the rest patches.
  /// @throws InputError when the source changed since segmentation or the pose does not fit.
  PartColours(const std::string& rigPath, const PartFieldSet& parts,
              const std::vector<Mat4>* posed = nullptr);
  ~PartColours();
  PartColours(const PartColours&) = delete;
  PartColours& operator=(const PartColours&) = delete;

  /// Linear base colour of part `part` (an index into `parts`) at bone-local point `local`;
  /// a part without triangles gives the character's mean vertex colour.
  Vec3 at(int part, Vec3 local) const;
  /// Lines from reading the character's colours (core/character.h Character::warnings).
  const std::vector<std::string>& warnings() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace charmix
