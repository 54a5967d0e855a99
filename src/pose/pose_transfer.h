/// @file pose_transfer.h
/// @brief Pose transfer (paper §6): deltas on the unified skeleton to deltas on the source
/// and target skeletons, and a character's own clip onto the unified skeleton.
///
/// Constrained bones copy the delta both ways (Rot_s = Rot_d = Rot_k). In a 1-to-many
/// pair the chain's bones copy their unified bones' deltas; the single bone takes the
/// chain's composed rotation, turned so its axis points along the posed chain's chord
/// (head of the first to tail of the last): that keeps the chain's accumulated twist,
/// aligns the single bone with where the chain ends, and is exact when the chain moves
/// rigidly, which the paper's average of joint angles is not. Virtual bones drive only
/// the side that exists. Root translations scale with the characters' heights.
#pragma once

#include <vector>

#include "core/math.h"
#include "core/unified_skeleton.h"

namespace charmix {

struct TransferInput {
  const UnifiedSkeleton* unified = nullptr;
  const Skeleton* source = nullptr;
  const Skeleton* target = nullptr;
  double sourceHeight = 1, targetHeight = 1;  ///< rest heights, world units
};

enum class Side { Source, Target };

/// Unified deltas under which the unified skeleton, with the geometry it has where it is
/// this character (`atEnd`: made at t = 0 for the source, 1 for the target), is posed
/// exactly as `characterDeltas` pose the character, in world space, bone by bone: each
/// unified bone with a piece of the character follows that bone rigidly (P_b R_b^-1 R_k),
/// whatever lies between them in either hierarchy (bones absorbed into a root run, void
/// bones, satellites, a single bone split into pieces, frames that differ); a bone the
/// character lacks follows its unified parent. Translations are then sized for
/// `in.unified`, as every delta of a pose file is.
std::vector<Mat4> unifiedFromCharacterExact(const TransferInput& in, const UnifiedSkeleton& atEnd,
                                            Side side, const std::vector<Mat4>& characterDeltas);

/// A character's deltas from the unified deltas.
std::vector<Mat4> characterFromUnified(const TransferInput& in, Side side,
                                       const std::vector<Mat4>& unifiedDeltas);

/// Removes root motion: the world-horizontal (x, z) part of every root bone's translation.
void removeRootMotion(const Skeleton& skeleton, std::vector<Mat4>& deltas);

}  // namespace charmix
