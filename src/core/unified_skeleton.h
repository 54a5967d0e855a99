/// @file unified_skeleton.h
/// @brief The unified skeleton's types (paper §5): what every stage after correspondence
/// reads from `unified.json`. Built by the unify stage (unify/unified_skeleton.h); its
/// topology (names, parents, types, order) depends only on the correspondence, never on t.
#pragma once

#include <string>
#include <vector>

#include "core/skeleton.h"

namespace charmix {

enum class UnifiedType { Constrained, Loose, Virtual };
const char* unifiedTypeName(UnifiedType type);

/// What a unified bone stands for on one character: a bone, or a piece of one (loose
/// bones split a single bone), or nothing (void).
struct BoneRef {
  int bone = -1;           ///< index in that character's skeleton; -1 = void
  double from = 0, to = 1; ///< fraction of the bone's length this piece covers
  bool empty() const { return bone < 0; }
  /// A sliver: the share of a single bone that unify gives a part-less chain bone (the
  /// fox's b_Root_00 against CesiumMan's pelvis). It carries none of the bone's part.
  bool sliver() const { return !empty() && to - from <= 2 * kSliverShare; }
  static constexpr double kSliverShare = 1e-9;
};

struct UnifiedBone {
  std::string name;
  int parent = -1;
  UnifiedType type = UnifiedType::Constrained;
  BoneRef source, target;
  // Geometry at t, world rest space of the unified character.
  Vec3 head, tail;
  double length = 0;
  Mat3 frame;  ///< y along the bone, damped track from the parent (as rig frames)
  Box box;     ///< part box in this bone's local frame, lerped (paper lerp_box)
  /// The reference part boxes this bone maps into (paper §7.1), each in its own bone's
  /// local frame (the whole bone's frame, also for pieces); empty for void.
  Box sourceBox, targetBox;
};

struct UnifiedSkeleton {
  double t = 0;
  std::vector<UnifiedBone> bones;  ///< parents before children
  int find(const std::string& name) const;
};

/// The unified skeleton as a plain Skeleton (names, parents, heads, tails, frames, boxes as
/// parts), for posedTransforms().
Skeleton asSkeleton(const UnifiedSkeleton& unified);

}  // namespace charmix
