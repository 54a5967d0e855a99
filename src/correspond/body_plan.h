/// @file body_plan.h
/// @brief Body parts read off a skeleton and the geometry its bones carry, with no use of
/// bone names: the trunk, the neck and head, tails, the limbs by side, fore or hind, and
/// how far down its limb a bone lies (the limb, its end, the digits). The correspondence
/// costs compare two characters by these parts (CostSettings::bodyPartWeight), so that a
/// foreleg meets an arm and a hoof on an IK bone a hand, whatever the rigs call them.
#pragma once

#include <string>
#include <vector>

#include "core/body_parts.h"
#include "core/skeleton.h"
#include "correspond/bone_costs.h"

namespace charmix {

/// Per bone of `sk`, its body part in the vocabulary of core/body_parts.h: "spine",
/// "neck", "head", "jaw", "ear.L", "tail", "fin", "arm.L", "hand.L", "finger.L", "leg.L",
/// "foot.L", "toe.L", "leg1.L" ... "leg4.L" (more than one limb of a kind on a side), and
/// "helper:PART" for a bone without geometry. `c` is `sk` normalised (normaliseSkeleton).
///
/// How: subtrees beside the body (IK feet) hang from the body bone nearest them. A limb
/// is a subtree whose first bone leaves the midline; the head lies at the far end of the
/// midline path that reaches furthest along the body axis, the neck between it and the
/// last fork a limb hangs from; small limbs beyond that fork are the head's (ears,
/// pincers). Midline branches off the trunk behind the last fork of the hind limbs are
/// tails. On each side, limbs hanging further along the body axis are fore limbs; a
/// side's only limb is a fore limb unless its end reaches the floor. Down a limb, the end
/// begins after its last long bone (at least 0.45 of its longest) and digits below the
/// first fork of two branches with geometry.
std::vector<std::string> inferBodyParts(const Skeleton& sk, const CorrSkeleton& c);

/// Per bone, its parent in the body tree with each subtree beside it (IK feet, detached
/// roots) hung from the nearest bone of the tree grown so far, nearest first: a hoof on
/// an IK bone hangs from its leg's shin. -1 for the body root and the bones above it.
std::vector<int> bodyParents(const Skeleton& sk, const CorrSkeleton& c);

/// The inferred parts as a tag set (core/body_parts.h), for deriveLabels.
BoneTags bodyPartTags(const Skeleton& sk, const CorrSkeleton& c);

/// Per pair of bones and per bone, whether two characters' inferred body parts disagree:
/// the pair joins parts the convention keeps apart, or the bone has geometry and its
/// counterpart exists on the other character but the bone goes to void.
struct BodyPartAgreement {
  int sourceBones = 0, targetBones = 0;
  std::vector<char> pairApart;  ///< source-major, sourceBones x targetBones
  std::vector<char> sourceKeep, targetKeep;  ///< per bone: must not go to void
  bool apart(int s, int d) const { return pairApart[size_t(s) * targetBones + d] != 0; }
};
BodyPartAgreement bodyPartAgreement(const Skeleton& source, const CorrSkeleton& s,
                                    const Skeleton& target, const CorrSkeleton& d);

}  // namespace charmix
