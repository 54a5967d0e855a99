/// @file unified_skeleton.h
/// @brief The unified skeleton at step t (paper §5, supplement Algorithm 2): constrained
/// bones from 1-to-1 pairs, loose bones from 1-to-many pairs (the single bone split in
/// proportion to the chain's lengths), virtual bones from 1-to-void pairs. Its topology
/// (names, parents, types, order) depends only on the correspondence, never on t.
#pragma once

#include <string>
#include <vector>

#include "core/skeleton.h"

namespace charmix {

struct Correspondence;
struct RigFile;

enum class UnifiedType { Constrained, Loose, Virtual };
const char* unifiedTypeName(UnifiedType type);

/// What a unified bone stands for on one character: a bone, or a piece of one (loose
/// bones split a single bone), or nothing (void).
struct BoneRef {
  int bone = -1;           ///< index in that character's skeleton; -1 = void
  double from = 0, to = 1; ///< fraction of the bone's length this piece covers
  bool empty() const { return bone < 0; }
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

/// Builds the unified skeleton. Pairs must cover both skeletons (checkCovers).
/// @throws InputError naming `correspondenceFile` for pairs the hierarchy cannot place.
UnifiedSkeleton buildUnifiedSkeleton(const Correspondence& corr, const RigFile& source,
                                     const RigFile& target, double t,
                                     const std::string& correspondenceFile);

/// A character's bone box used for mapping: empty parts become a thin box about the bone
/// axis, and every extent is at least `minExtent` (bounding-box mapping divides by it).
Box mappingBox(const Bone& bone, double minExtent);

}  // namespace charmix
