/// @file skeleton.h
/// @brief Bones and skeletons as every stage sees them: world-space rest heads and tails,
/// damped-track local frames and the bone-local box of each bone's part.
#pragma once

#include <string>
#include <vector>

#include "core/math.h"

namespace charmix {

/// Axis-aligned box; empty when min > max on any axis.
struct Box {
  Vec3 min{1, 1, 1};
  Vec3 max{-1, -1, -1};
  bool empty() const { return min.x > max.x || min.y > max.y || min.z > max.z; }
  void extend(Vec3 p) {
    if (empty()) {
      min = max = p;
    } else {
      min = cwiseMin(min, p);
      max = cwiseMax(max, p);
    }
  }
  Vec3 center() const { return (min + max) * 0.5; }
  Vec3 extents() const { return max - min; }
};

struct Bone {
  std::string name;           ///< unique; glTF node name or a deterministic substitute
  int parent = -1;            ///< index into Skeleton::bones, -1 for a root
  std::vector<int> children;  ///< indices, in source order
  int node = -1;              ///< glTF node index; -1 for RigNet input
  int level = 0;              ///< hierarchy depth: 0 for roots
  Vec3 head;                  ///< rest world position of the joint
  Vec3 tail;                  ///< rest world position of the bone's end (DESIGN.md rule)
  double length = 0;          ///< |tail - head|, world units
  /// Bone-to-world rotation: columns are the bone's x, y, z axes in world space; y runs
  /// head to tail. Right-handed and orthonormal.
  Mat3 frame;
  /// Tight box of the part's vertices in bone-local coordinates (origin at the head,
  /// axes of `frame`), world units. Empty when no vertex is labelled with this bone.
  Box part;
  int partVertices = 0;  ///< number of rest vertices labelled with this bone
};

/// Whether a bone's part has geometry of its own: labelled vertices whose box reaches
/// 1/256 of the rest height (half a voxel at the default resolution) on some axis. A few
/// coincident vertices (the fox's thighs: six at the knee) give no box to map through and
/// no solid the neighbouring patches, which hold every triangle touching them, lack; such
/// a part is treated as empty by voxelize (no grid) and unify (a thin box on the bone).
bool hasPartGeometry(const Bone& bone, double restHeight);

struct Skeleton {
  /// Parents precede their children (depth-first pre-order).
  std::vector<Bone> bones;

  int size() const { return static_cast<int>(bones.size()); }
  /// Index of the bone called `name`, or -1.
  int find(const std::string& name) const;
  std::vector<int> roots() const;
  /// Whether bone `a` lies strictly above bone `b`.
  bool isAncestor(int a, int b) const;
  /// World point in the bone's local frame.
  Vec3 toLocal(int bone, Vec3 world) const;
};

}  // namespace charmix
