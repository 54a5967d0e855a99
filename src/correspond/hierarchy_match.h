/// @file hierarchy_match.h
/// @brief Xu et al.'s [XLY*22] recursive hierarchical correspondence with CharacterMixer's
/// costs (paper §4.1): memoised subtree costs, exact assignments with void at every
/// level, and the 1-to-1 pairs read out of the root's recursion, so the result respects
/// both hierarchies. User edits (paper Fig. 5) enter as constraints on the recursion.
#pragma once

#include <utility>
#include <vector>

#include "correspond/bone_costs.h"

namespace charmix {

/// Pairs a user fixed in advance. Indices are input bone indices of each skeleton.
struct MatchConstraints {
  std::vector<std::pair<int, int>> pairs;  ///< (source bone, target bone) forced 1-to-1
  std::vector<int> sourceVoid, targetVoid;  ///< bones forced to void
  /// (source bone, target bone) that may not pair 1-to-1 (the detached-root pass of
  /// correspondSkeletons); unlike a user's edit these are never reported.
  std::vector<std::pair<int, int>> forbidden;
};

struct HierarchyMatch {
  /// 1-to-1 pairs of input bone indices (source, target), excluding the virtual roots.
  std::vector<std::pair<int, int>> pairs;
  std::vector<double> pairCost;  ///< per pair: its memoised subtree cost C(s, d)
  double totalCost = 0;          ///< C(virtual root, virtual root); kForbidden if none
  bool feasible = true;          ///< false when the constraints admit no hierarchical match
};

/// Memoised recursion over two normalised skeletons. `subtreeCost` is available after
/// `solve()` for Algorithm 1's chain costs.
class HierarchyMatcher {
 public:
  HierarchyMatcher(const CorrSkeleton& source, const CorrSkeleton& target,
                   const BoneCosts& costs, const MatchConstraints& constraints);

  HierarchyMatch solve();
  /// C(a, b) of Xu et al. for nodes a (source), b (target); kForbidden when impossible.
  double subtreeCost(int a, int b);
  /// The cost of sending the subtree of `node` to void (kForbidden if it holds a forced
  /// pair).
  double subtreeVoidCost(int node, bool fromSource) const {
    return fromSource ? voidS_[node] : voidD_[node];
  }

 private:
  enum class Choice { None, LeafLeaf, Pair, SkipSource, SkipTarget };
  struct Entry {
    bool done = false;
    double cost = 0;
    Choice choice = Choice::None;
    std::vector<std::pair<int, int>> childPairs;  ///< node pairs of the chosen H(X, Y)
  };
  Entry& entry(int a, int b) { return memo_[size_t(a) * (dst_.bones + 1) + b]; }
  const Entry& compute(int a, int b);
  /// Optimal assignment with void between node sets X (source) and Y (target).
  /// `requirePair`: Xu et al.'s "no real pair costs infinity", needed when a or b is
  /// skipped (else the option is just everything void); when a and b are themselves a pair
  /// their children may all go void.
  double assign(const std::vector<int>& X, const std::vector<int>& Y,
                std::vector<std::pair<int, int>>* pairs, bool requirePair = true);
  /// H(children(a), children(b)), also trying each branching child replaced by the
  /// children of its first fork (CostSettings::flattenForks).
  double assignChildren(int a, int b, std::vector<std::pair<int, int>>* pairs);
  /// The fork below child `c` (first bone with two or more children down its chain), or
  /// -1; `*price` is the void cost of the bones skipped on the way, fork included.
  int forkBelow(const CorrSkeleton& sk, const std::vector<int>& forced, int c,
                double* price) const;
  /// What skipping `node` (void while its children are matched) adds.
  double skipCharge(int node, bool fromSource) const;
  bool canPair(int a, int b) const;
  bool consistent(int a, int b) const;
  void readOut(int a, int b, HierarchyMatch& out);

  const CorrSkeleton& src_;
  const CorrSkeleton& dst_;
  const BoneCosts& costs_;
  MatchConstraints c_;
  std::vector<int> forcedS_, forcedD_;      ///< forced partner node, -1 none, -2 void
  std::vector<double> voidS_, voidD_;       ///< subtree-to-void costs
  std::vector<char> allVoidS_, allVoidD_;   ///< every bone of the subtree forced to void
  std::vector<std::pair<int, int>> forbidden_;  ///< sorted
  std::vector<Entry> memo_;
};

}  // namespace charmix
