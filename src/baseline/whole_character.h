/// @file whole_character.h
/// @brief One character as the rig-oblivious baselines see it: a single signed distance
/// field for the whole rest-pose body (the union, by min, of its parts.vdb fields), with
/// the placement that normalises it (DESIGN.md: centre at the body root's head, scale by
/// the rest height).
#pragma once

#include <memory>
#include <string>

#include "core/math.h"
#include "core/skeleton.h"

namespace charmix {

class WholeCharacter {
 public:
  /// Loads `input`: a segment output folder or its rig.json (parts.vdb beside it is used
  /// when present, else the rig is voxelized), or a character file (.glb, .gltf, RigNet
  /// .obj), which is segmented and voxelized in a temporary folder first.
  /// @param resolution voxels across the largest rest extent when voxelizing here
  /// @throws InputError naming the file, UnsupportedError.
  static WholeCharacter load(const std::string& input, int resolution);
  WholeCharacter(WholeCharacter&&) noexcept;
  ~WholeCharacter();

  const std::string& name() const { return name_; }
  /// Head of the body root (the root with the largest subtree, moved down past bones
  /// without geometry), world.
  Vec3 root() const { return root_; }
  double height() const { return height_; }  ///< rest height (Y extent), world units
  Box bounds() const { return bounds_; }     ///< rest-mesh box, world
  double voxelSize() const;                  ///< of the part fields, world units
  /// Signed distance to the whole body at a world point, world units (negative inside).
  /// Exact near the surface, as the part fields are; further out it only keeps its sign
  /// and grows. Thread-safe.
  double value(Vec3 world) const;
  /// The same in normalised coordinates q = (world - root) / height, normalised units.
  double normalisedValue(Vec3 q) const { return value(root_ + q * height_) / height_; }
  /// Whether the rest mesh carries base colours (rest.ply of a rig whose mesh.colours is
  /// "base"); without, colourAt gives white.
  bool hasColour() const;
  /// Linear base colour of the rest-mesh point nearest a world point: the rest.ply's
  /// vertex colours (8-bit sRGB) decoded and interpolated barycentrically. Thread-safe.
  Vec3 colourAt(Vec3 world) const;

 private:
  WholeCharacter();
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string name_;
  Vec3 root_;
  double height_ = 1;
  Box bounds_;
};

}  // namespace charmix
