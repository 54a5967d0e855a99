/// @file chain_grouping.h
/// @brief Supplement Algorithm 1: turns void chains hanging under 1-to-1 pairs into
/// 1-to-1 and 1-to-many pairs, so a one-bone head can match a four-bone head (paper §4.2).
#pragma once

#include <functional>
#include <utility>
#include <vector>

#include "correspond/bone_costs.h"

namespace charmix {

/// A correspondence pair in input bone indices. One side empty means void; a side with
/// several bones is a chain (top first) matched to a single bone on the other side.
struct BonePair {
  std::vector<int> source, target;
  double cost = -1;  ///< the pair's cost when known (1-to-1 pairs), else -1
};

/// Extensions of Algorithm 1 (CostSettings holds the measured defaults).
struct ChainGroupingOptions {
  /// A run of void bones on one side *between* two paired bones (a three-bone neck
  /// against a one-bone neck) joins its parent's pair as a chain, since Algorithm 1 only
  /// groups chains that hang under a pair on both sides. Runs that end in a leaf (a
  /// tail, toes) stay void.
  bool absorbInteriorRuns = true;
  /// With absorbInteriorRuns, a void run down to a fork joins its parent's pair too.
  bool absorbForkRuns = true;
  /// A void run from a root of the skeleton down to a paired bone joins that pair at
  /// its top (helper joints above the body: the fox's _rootJoint).
  bool absorbRootRuns = false;
  /// When set, a void chain may stay void: the chains under a pair are assigned with
  /// void (a chain pair only where its cost is below both chains' void costs, given by
  /// `chainVoidCost(top, fromSource)`) instead of Algorithm 1's plain assignment.
  std::function<double(int, bool)> chainVoidCost;
  /// Chains whose tops are spokes pointing apart (opposedSpokes) stay void instead of
  /// pairing (CostSettings::opposedSpokesStayApart).
  bool opposedSpokesStayVoid = false;
  /// With absorbInteriorRuns, a void run on the midline hanging from the body root above
  /// a plain chain (no fork below it) stays void instead of joining the pair below
  /// (CostSettings::bodySpokesStayVoid).
  bool bodySpokesStayVoid = false;
  /// With absorbInteriorRuns, the bulky midline run that stays void (more part volume
  /// than the bone below) does so only above a plain chain; above a fork it joins the
  /// pair below (CostSettings::spineRunsJoinBelow).
  bool spineRunsJoinBelow = false;
  /// A midline bone that hangs from the body root, is paired one-to-one and holds more
  /// part volume than the whole plain chain below it does not take in the void run below
  /// it: the run takes its place in the pair and it stays void (CostSettings::
  /// bulkySpokesLeavePairs).
  bool bulkySpokesLeavePairs = false;
  /// Pairs a user forced (source, target): they stay one-to-one, no run joins them.
  std::vector<std::pair<int, int>> fixedPairs;
};

/// Groups void bones of `initial` (1-to-1 pairs from the recursion; every bone not in a
/// pair is void). `chainCost(s, d)` is the branch-to-branch cost between the chains'
/// top bones (supplement §1.5). Bones in `keepVoid` (user edits) are never grouped.
/// Returns every bone of both skeletons in exactly one pair: 1-to-1 first, then
/// 1-to-many, then 1-to-void.
std::vector<BonePair> groupVoidChains(const CorrSkeleton& source, const CorrSkeleton& target,
                                      const std::vector<std::pair<int, int>>& initial,
                                      const std::vector<double>& initialCost,
                                      const std::function<double(int, int)>& chainCost,
                                      const std::vector<int>& keepVoidSource,
                                      const std::vector<int>& keepVoidTarget,
                                      const ChainGroupingOptions& options = {});

}  // namespace charmix
