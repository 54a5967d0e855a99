/// @file lost_limbs.h
/// @brief Limbs a correspondence sends to void on both characters where they could pair,
/// so that both vanish from the in-between (a biped's arms and a quadruped's forelegs),
/// heads and tips it leaves off their counterparts, and the user edits that would pair
/// them (the repairs of correspondSkeletons). No labels: only the pairs and the skeletons.
#pragma once

#include <utility>
#include <vector>

#include "core/skeleton.h"
#include "correspond/bone_costs.h"
#include "correspond/chain_grouping.h"

namespace charmix {

/// Pairs (source limb top, target limb top), one per limb both characters lose. A limb
/// top is a bone under the body root (not an IK satellite beside it) hanging from a fork
/// (not the tip of a chain the other side is shorter by), void with its whole subtree,
/// which holds part geometry. A source limb and a target limb are reported together when
/// they lie on one side (left, right or middle) and in one half along the body (the spine
/// frame's Y: arms with forelegs, not with hind legs), their heads lie within 0.6 rest heights
/// of each other (`S`, `D`: the skeletons normalised by normaliseSkeleton), their chain
/// lengths differ by at most 2.5 times, and the pairs holding their parents lie on one
/// path in both hierarchies, so that the edit `source top -> target top` can be honoured.
/// With `opposedApart`, spokes that point apart (opposedSpokes) are not reported.
std::vector<std::pair<int, int>> lostLimbs(const Skeleton& source, const CorrSkeleton& S,
                                           const Skeleton& target, const CorrSkeleton& D,
                                           const std::vector<BonePair>& pairs,
                                           bool opposedApart = true);

/// Pairs (source bone, target bone) that would keep a lost tip: a leaf on the midline,
/// paired one-to-one with a midline bone of the other side whose whole subtree is void
/// and a single chain, ending in a tip with more part vertices than the leaf's partner
/// and at least 0.25 times the leaf's share of its own character's vertices (a one-bone
/// head against the base of a two-bone neck, the head beyond it void; not a spider's
/// pincer for a fox's head). The edit pairs the leaf with that tip.
std::vector<std::pair<int, int>> lostTips(const Skeleton& source, const CorrSkeleton& S,
                                          const Skeleton& target, const CorrSkeleton& D,
                                          const std::vector<BonePair>& pairs);

/// Per head chain, the pairs (source bone, target bone) that move it one bone down onto
/// its head:
/// a midline leaf with part vertices (a head) paired one-to-one with a bone without any
/// (the spider's part-less JawBase), whose parent has some and is paired one-to-one with
/// the leaf's parent. From that parent up, while its partner lies on a single chain of the
/// leaf's side (one child each), each bone takes the bone below its partner: the spider's
/// Head the horse's Head, its NeckBase the Neck; the top of the chain (the horse's
/// Shoulders, torso) is left to the re-solve. Both directions are scanned.
std::vector<std::vector<std::pair<int, int>>> shiftedHeadChains(const Skeleton& source,
                                                                const CorrSkeleton& S,
                                                                const Skeleton& target,
                                                                const CorrSkeleton& D,
                                                                const std::vector<BonePair>& pairs);

/// A character's head: of the midline leaves under the body root that hold part vertices
/// and lie beyond the limb centre along the body (CorrSkeleton::limbCentre: above a
/// biped's arms and legs, in front of a quadruped's legs), the one with the most part
/// vertices; -1 if none (the spider, whose head has jaws below it).
int headTip(const Skeleton& sk, const CorrSkeleton& c);

/// The pair (source head, target head) (headTip) when one of the two is void and the other
/// is paired with some other bone (a KayKit biped's big head with the cow's `Back`, the
/// cow's neck chain and head void); none otherwise.
std::vector<std::pair<int, int>> lostHeads(const Skeleton& source, const CorrSkeleton& S,
                                           const Skeleton& target, const CorrSkeleton& D,
                                           const std::vector<BonePair>& pairs);

}  // namespace charmix
