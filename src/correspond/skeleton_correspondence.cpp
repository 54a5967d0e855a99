#include "correspond/skeleton_correspondence.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "correspond/assignment.h"

namespace charmix {
namespace {

double segmentDistance(Vec3 p, Vec3 a, Vec3 b) {
  Vec3 ab = b - a;
  double l2 = dot(ab, ab);
  double t = l2 > 0 ? std::clamp(dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
  return length(p - (a + ab * t));
}

/// Satellites of a skeleton: the tops of the subtrees outside the body tree that are
/// neither under the body root nor above it (IK feet and pole targets beside the body
/// under a floor bone, detached IK roots), each with the bone under the body root
/// nearest its head.
struct Satellites {
  std::vector<int> above;                  ///< the body root and its ancestors
  std::vector<std::pair<int, int>> tops;   ///< (satellite top, attachment bone)
};

Satellites satellites(const Skeleton& sk, const CorrSkeleton& c) {
  Satellites out;
  if (c.bodyRoot < 0) return out;
  const int n = sk.size();
  std::vector<char> under(n, 0), above(n, 0);
  for (int p = c.bodyRoot; p >= 0; p = sk.bones[p].parent) above[p] = 1, out.above.push_back(p);
  for (int i = 0; i < n; ++i)
    under[i] = i == c.bodyRoot || (sk.bones[i].parent >= 0 && under[sk.bones[i].parent]);
  for (int i = 0; i < n; ++i) {
    if (under[i] || above[i]) continue;
    const int p = sk.bones[i].parent;
    if (p >= 0 && !above[p]) continue;  // inside a satellite subtree
    int best = -1;
    double bestDistance = std::numeric_limits<double>::infinity();
    for (int j = 0; j < n; ++j) {
      if (!under[j]) continue;
      double d = segmentDistance(sk.bones[i].head, sk.bones[j].head, sk.bones[j].tail);
      if (d < bestDistance) bestDistance = d, best = j;
    }
    out.tops.push_back({i, best});
  }
  return out;
}

bool onOnePath(const Skeleton& sk, int a, int b) {
  return a == b || sk.isAncestor(a, b) || sk.isAncestor(b, a);
}

/// The partner of `bone` or of its nearest ancestor with one in `partner`, or -1.
int partnerAbove(const Skeleton& sk, const std::vector<int>& partner, int bone) {
  for (int p = bone; p >= 0; p = sk.bones[p].parent)
    if (partner[p] >= 0) return partner[p];
  return -1;
}

/// Pairs the first pass's limbs rule out: a satellite pairs only with a satellite whose
/// attachment lies on one path with the partner of its own attachment, both ways, and
/// never with the other body root or the bones above it.
std::vector<std::pair<int, int>> satelliteConflicts(const Skeleton& S, const CorrSkeleton& cs,
                                                   const Skeleton& D, const CorrSkeleton& cd,
                                                   const HierarchyMatch& first,
                                                   const MatchConstraints& user) {
  Satellites ss = satellites(S, cs), sd = satellites(D, cd);
  std::vector<std::pair<int, int>> out;
  if (ss.tops.empty() && sd.tops.empty()) return out;
  std::vector<int> partnerS(S.size(), -1), partnerD(D.size(), -1);
  for (auto [s, d] : first.pairs) partnerS[s] = d, partnerD[d] = s;
  auto add = [&](int s, int d) {
    if (std::find(user.pairs.begin(), user.pairs.end(), std::make_pair(s, d)) == user.pairs.end())
      out.push_back({s, d});
  };
  for (auto [r, attach] : ss.tops) {
    for (int a : sd.above) add(r, a);
    const int mine = partnerAbove(S, partnerS, attach);
    for (auto [q, other] : sd.tops) {
      const int theirs = partnerAbove(D, partnerD, other);
      const bool fits = mine >= 0 && theirs >= 0 && onOnePath(D, mine, other) &&
                        onOnePath(S, theirs, attach);
      if (!fits) add(r, q);
    }
  }
  for (auto [q, attach] : sd.tops)
    for (int a : ss.above) add(a, q);
  return out;
}

}  // namespace

std::string hierarchyBreak(const Skeleton& S, const Skeleton& D, const std::vector<BonePair>& pairs) {
  for (const BonePair& p : pairs) {
    if (p.source.empty() || p.target.empty()) continue;
    for (const BonePair& q : pairs) {
      if (&p == &q || q.source.empty() || q.target.empty()) continue;
      const bool s = S.isAncestor(p.source.front(), q.source.front());
      const bool d = D.isAncestor(p.target.front(), q.target.front());
      if (s != d) {
        return S.bones[q.source.front()].name + " -> " + D.bones[q.target.front()].name +
               (s ? " lies below " : " does not lie below ") + S.bones[p.source.front()].name +
               " on the source side but " + (d ? "below " : "not below ") +
               D.bones[p.target.front()].name + " on the target side";
      }
    }
  }
  return "";
}

SkeletonCorrespondence correspondSkeletons(const Skeleton& source, double sourceHeight,
                                           const Skeleton& target, double targetHeight,
                                           const CostSettings& settings,
                                           const MatchConstraints& constraints,
                                           const CostOverride& override) {
  CorrSkeleton s = normaliseSkeleton(source, sourceHeight, settings.normalise);
  CorrSkeleton d = normaliseSkeleton(target, targetHeight, settings.normalise);
  BoneCosts costs(s, d, settings, override);
  // A matcher holds references to the costs and skeletons; the second pass (satellites)
  // gets its own, and chain costs are read from whichever pass is kept.
  std::optional<HierarchyMatcher> first, second;
  first.emplace(s, d, costs, constraints);
  HierarchyMatch initial = first->solve();
  if (settings.detachedRootsFollowLimbs && initial.feasible) {
    std::vector<std::pair<int, int>> conflicts =
        satelliteConflicts(source, s, target, d, initial, constraints);
    if (!conflicts.empty()) {
      MatchConstraints refined = constraints;
      refined.forbidden.insert(refined.forbidden.end(), conflicts.begin(), conflicts.end());
      second.emplace(s, d, costs, refined);
      HierarchyMatch again = second->solve();
      if (again.feasible)
        initial = std::move(again);
      else
        second.reset();
    }
  }
  HierarchyMatcher& matcher = second ? *second : *first;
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
  ChainGroupingOptions grouping;
  grouping.absorbInteriorRuns = settings.absorbInteriorRuns;
  grouping.absorbLeafRuns = settings.absorbLeafRuns;
  grouping.absorbRootRuns = settings.absorbRootRuns;
  grouping.absorbForkRuns = settings.absorbForkRuns;
  grouping.groupForestRoots = settings.groupForestRoots;
  grouping.fixedPairs = constraints.pairs;
  if (settings.chainsMayStayVoid)
    grouping.chainVoidCost = [&](int node, bool fromSource) {
      return matcher.subtreeVoidCost(node, fromSource);
    };
  out.pairs = groupVoidChains(
      s, d, initial.pairs, initial.pairCost, chainCost, constraints.sourceVoid,
      constraints.targetVoid,
      grouping);
  return out;
}

}  // namespace charmix
