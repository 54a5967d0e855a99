/// @file skeleton_correspondence.h
/// @brief The whole correspondence of paper §4: normalise both skeletons, run the
/// hierarchical recursion (§4.1) under the user's constraints, then group void chains
/// (§4.2, supplement Algorithm 1).
#pragma once

#include <string>
#include <vector>

#include "core/skeleton.h"
#include "correspond/bone_costs.h"
#include "correspond/chain_grouping.h"
#include "correspond/hierarchy_match.h"

namespace charmix {

struct SkeletonCorrespondence {
  std::vector<BonePair> pairs;  ///< every bone of both skeletons exactly once
  double totalCost = 0;         ///< the root recursion's cost
  double voidFactor = 0;        ///< the leaf-to-void factor used (α or its variant)
  bool feasible = true;         ///< false when the constraints admit no hierarchical match
};

/// Where `pairs` break a hierarchy, or "" when they respect both: for any two pairs with
/// bones on both sides, the one's top source bone lies below the other's top source bone
/// exactly when its top target bone lies below the other's top target bone. (Which bone
/// of a chain a limb hangs from is unify's concern: see buildUnifiedSkeleton.)
std::string hierarchyBreak(const Skeleton& source, const Skeleton& target,
                           const std::vector<BonePair>& pairs);

/// `sourceHeight`, `targetHeight`: rest heights in each skeleton's world units (<= 0:
/// use the skeleton's extent). Constraints index each skeleton's bones; `override`
/// replaces the cost terms (see CostOverride).
SkeletonCorrespondence correspondSkeletons(const Skeleton& source, double sourceHeight,
                                           const Skeleton& target, double targetHeight,
                                           const CostSettings& settings,
                                           const MatchConstraints& constraints = {},
                                           const CostOverride& override = {});

}  // namespace charmix
