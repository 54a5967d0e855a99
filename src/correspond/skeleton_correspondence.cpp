#include "correspond/skeleton_correspondence.h"

#include "correspond/assignment.h"

namespace charmix {

SkeletonCorrespondence correspondSkeletons(const Skeleton& source, double sourceHeight,
                                           const Skeleton& target, double targetHeight,
                                           const CostSettings& settings,
                                           const MatchConstraints& constraints) {
  CorrSkeleton s = normaliseSkeleton(source, sourceHeight, settings.normalise);
  CorrSkeleton d = normaliseSkeleton(target, targetHeight, settings.normalise);
  BoneCosts costs(s, d, settings);
  HierarchyMatcher matcher(s, d, costs, constraints);
  HierarchyMatch initial = matcher.solve();
  SkeletonCorrespondence out;
  out.totalCost = initial.totalCost;
  out.voidFactor = costs.voidFactor();
  out.feasible = initial.feasible;
  if (!initial.feasible) return out;
  // Supplement §1.5: chains are matched by the branch-to-branch cost of their top bones,
  // the memoised subtree cost plus Eq. 2.
  auto chainCost = [&](int a, int b) {
    double c = matcher.subtreeCost(a, b);
    return c >= kForbidden ? kForbidden : c + costs.branchTerm(a, b);
  };
  out.pairs = groupVoidChains(
      s, d, initial.pairs, initial.pairCost, chainCost, constraints.sourceVoid,
      constraints.targetVoid,
      {settings.absorbInteriorRuns, settings.absorbRootRuns, settings.groupForestRoots, constraints.pairs});
  return out;
}

}  // namespace charmix
