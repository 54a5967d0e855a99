/// @file satellites.h
/// @brief Subtrees beside the body tree (IK feet and pole targets under a floor bone,
/// detached IK roots) and the body bone each one belongs to.
#pragma once

#include <utility>
#include <vector>

#include "core/skeleton.h"
#include "correspond/bone_costs.h"

namespace charmix {

/// Satellites of a skeleton: the tops of the subtrees outside the body tree that are
/// neither under the body root nor above it (IK feet and pole targets beside the body
/// under a floor bone, detached IK roots), each with the bone under the body root
/// nearest its head.
struct Satellites {
  std::vector<int> above;                  ///< the body root and its ancestors
  std::vector<std::pair<int, int>> tops;   ///< (satellite top, attachment bone)
  std::vector<char> solid;                 ///< per top: its subtree holds part vertices
};

Satellites satellites(const Skeleton& sk, const CorrSkeleton& c);

/// Distance from `p` to the segment from `a` to `b` (a bone, head to tail).
double segmentDistance(Vec3 p, Vec3 a, Vec3 b);

}  // namespace charmix
