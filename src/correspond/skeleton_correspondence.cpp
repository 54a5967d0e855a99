#include "correspond/skeleton_correspondence.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "correspond/assignment.h"
#include "correspond/body_plan.h"
#include "correspond/lost_limbs.h"
#include "correspond/satellites.h"

namespace charmix {
namespace {

/// At most this many rounds of repairs (each may uncover the next: a limb kept, then
/// the tip a shifted neck left void).
constexpr int kRepairRounds = 3;

/// How far (in rest heights) a satellite's head may lie from its limb's end to continue it.
constexpr double kSatelliteReach = 0.03;

/// The bones paired with `bone` (of the source side when `fromSource`), or none.
std::vector<int> partnersOf(const std::vector<BonePair>& pairs, int bone, bool fromSource) {
  for (const BonePair& q : pairs) {
    const std::vector<int>& mine = fromSource ? q.source : q.target;
    if (std::find(mine.begin(), mine.end(), bone) != mine.end())
      return fromSource ? q.target : q.source;
  }
  return {};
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
/// never with the other body root or the bones above it; with `geometryApart`, only with
/// a satellite that holds part geometry when it does (CostSettings::
/// satellitesPairByGeometry).
std::vector<std::pair<int, int>> satelliteConflicts(const Skeleton& S, const CorrSkeleton& cs,
                                                    const Skeleton& D, const CorrSkeleton& cd,
                                                    const HierarchyMatch& first,
                                                    const MatchConstraints& user,
                                                    bool geometryApart, bool limbTopsApart) {
  Satellites ss = satellites(S, cs), sd = satellites(D, cd);
  std::vector<std::pair<int, int>> out;
  if (ss.tops.empty() && sd.tops.empty()) return out;
  std::vector<int> partnerS(S.size(), -1), partnerD(D.size(), -1);
  for (auto [s, d] : first.pairs) partnerS[s] = d, partnerD[d] = s;
  auto add = [&](int s, int d) {
    if (std::find(user.pairs.begin(), user.pairs.end(), std::make_pair(s, d)) == user.pairs.end())
      out.push_back({s, d});
  };
  for (size_t i = 0; i < ss.tops.size(); ++i) {
    const auto [r, attach] = ss.tops[i];
    for (int a : sd.above) add(r, a);
    const int mine = partnerAbove(S, partnerS, attach);
    for (size_t j = 0; j < sd.tops.size(); ++j) {
      const auto [q, other] = sd.tops[j];
      const int theirs = partnerAbove(D, partnerD, other);
      const bool fits = mine >= 0 && theirs >= 0 && onOnePath(D, mine, other) &&
                        onOnePath(S, theirs, attach);
      if (!fits || (geometryApart && ss.solid[i] != sd.solid[j])) add(r, q);
    }
  }
  for (auto [q, attach] : sd.tops)
    for (int a : ss.above) add(a, q);
  if (limbTopsApart) {
    for (int a = 0; a < S.size(); ++a)
      if (isLimbTop(cs, a))
        for (auto [q, attach] : sd.tops) add(a, q);
    for (int b = 0; b < D.size(); ++b)
      if (isLimbTop(cd, b))
        for (auto [r, attach] : ss.tops) add(r, b);
  }
  return out;
}

/// Satellites (subtrees beside the body: IK feet) that carry a body part the other
/// character has, left void by the hierarchical match, pair with the void chain of that
/// part below the bone their limb meets: the horse's hoof on an IK bone beside its leg
/// with the foot below the thigh and shin its leg took. The pair breaks the hierarchy on
/// the satellite's side; unify hangs it from the limb (buildUnifiedSkeleton) and pose
/// carries the satellite with the limb (characterFromUnified).
void pairLostSatellites(const Skeleton& S, const CorrSkeleton& cs, const Skeleton& D,
                        const CorrSkeleton& cd, const BodyPartAgreement& parts,
                        const MatchConstraints& user, std::vector<BonePair>& pairs) {
  for (const bool fromSource : {true, false}) {
    const Skeleton& A = fromSource ? S : D;
    const Skeleton& B = fromSource ? D : S;
    const CorrSkeleton& ca = fromSource ? cs : cd;
    const std::vector<char>& keepA = fromSource ? parts.sourceKeep : parts.targetKeep;
    const std::vector<char>& keepB = fromSource ? parts.targetKeep : parts.sourceKeep;
    const std::vector<int>& voidA = fromSource ? user.sourceVoid : user.targetVoid;
    const std::vector<int>& voidB = fromSource ? user.targetVoid : user.sourceVoid;
    auto mine = [&](BonePair& p) -> std::vector<int>& { return fromSource ? p.source : p.target; };
    auto other = [&](BonePair& p) -> std::vector<int>& { return fromSource ? p.target : p.source; };
    auto agree = [&](int a, int b) {
      return !(fromSource ? parts.apart(a, b) : parts.apart(b, a));
    };
    // The index of the void pair holding only `bone` (of A when `ofA`), or -1.
    auto voidPair = [&](int bone, bool ofA) {
      for (size_t i = 0; i < pairs.size(); ++i) {
        std::vector<int>& m = ofA ? mine(pairs[i]) : other(pairs[i]);
        std::vector<int>& o = ofA ? other(pairs[i]) : mine(pairs[i]);
        if (o.empty() && m.size() == 1 && m[0] == bone) return int(i);
      }
      return -1;
    };
    const std::vector<int> body = bodyParents(A, ca);
    for (auto [top, attach] : satellites(A, ca).tops) {
      if (!keepA[top] || std::count(voidA.begin(), voidA.end(), top) || voidPair(top, true) < 0)
        continue;
      const int limb = body[top];
      // Only a satellite that starts where its limb ends continues it: one whose head lies
      // off the limb's end (a horse's hoof control on the ground, ahead of the fetlock)
      // would part from the limb in the in-betweens.
      if (limb < 0 || length(A.bones[top].head - A.bones[limb].tail) > kSatelliteReach * ca.height)
        continue;
      auto held = std::find_if(pairs.begin(), pairs.end(), [&](BonePair& p) {
        return !other(p).empty() && std::count(mine(p).begin(), mine(p).end(), limb);
      });
      if (held == pairs.end()) continue;
      const int q = other(*held).back();
      // A bone of B the satellite may take: void, not forced void, of an agreeing part.
      auto takes = [&](int b) {
        return keepB[b] && !std::count(voidB.begin(), voidB.end(), b) && voidPair(b, false) >= 0 &&
               agree(top, b);
      };
      for (int r : B.bones[q].children) {
        if (!takes(r)) continue;
        std::vector<int> chain{r};
        while (B.bones[chain.back()].children.size() == 1 && takes(B.bones[chain.back()].children[0]))
          chain.push_back(B.bones[chain.back()].children[0]);
        pairs.erase(pairs.begin() + voidPair(top, true));
        for (int b : chain) pairs.erase(pairs.begin() + voidPair(b, false));
        BonePair made;
        mine(made) = {top};
        other(made) = chain;
        pairs.push_back(made);
        break;
      }
    }
  }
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

namespace {

/// The recursion and Algorithm 1 under `constraints`, on normalised skeletons; no void
/// run joins a forced pair. `parts`: the body-part term's table, or null without it.
SkeletonCorrespondence solve(const Skeleton& source, const CorrSkeleton& s, const Skeleton& target,
                             const CorrSkeleton& d, const CostSettings& settings,
                             const MatchConstraints& constraints, const CostOverride& override,
                             const BodyPartAgreement* parts) {
  BoneCosts costs(s, d, settings, override, parts);
  // A matcher holds references to the costs and skeletons; the second pass (satellites)
  // gets its own, and chain costs are read from whichever pass is kept.
  std::optional<HierarchyMatcher> first, second;
  first.emplace(s, d, costs, constraints);
  HierarchyMatch initial = first->solve();
  if (settings.detachedRootsFollowLimbs && initial.feasible) {
    std::vector<std::pair<int, int>> conflicts =
        satelliteConflicts(source, s, target, d, initial, constraints,
                           settings.satellitesPairByGeometry, settings.limbTopsNotSatellites);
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
  grouping.absorbRootRuns = settings.absorbRootRuns;
  grouping.absorbForkRuns = settings.absorbForkRuns;
  grouping.fixedPairs = constraints.pairs;
  grouping.opposedSpokesStayVoid = settings.opposedSpokesStayApart;
  grouping.bodySpokesStayVoid = settings.bodySpokesStayVoid;
  grouping.spineRunsJoinBelow = settings.spineRunsJoinBelow;
  grouping.bulkySpokesLeavePairs = settings.bulkySpokesLeavePairs;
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

bool oneToOne(const BonePair& p) {
  return p.source.size() == 1 && p.target.size() == 1;
}

/// The one-to-one pairs of two limbs' first bones (hanging from forks, off the midline)
/// in `pairs` that `repairs` does not name.
std::vector<std::pair<int, int>> otherLimbPairs(const CorrSkeleton& s, const CorrSkeleton& d,
                                                const std::vector<BonePair>& pairs,
                                                const std::vector<std::pair<int, int>>& repairs) {
  auto limb = [](const CorrSkeleton& c, int i) {
    return c.hangsFromFork(i) && sideOfMidline(c, i) != 0;
  };
  std::vector<std::pair<int, int>> out;
  for (const BonePair& p : pairs) {
    if (!oneToOne(p) || !limb(s, p.source[0]) || !limb(d, p.target[0])) continue;
    bool named = false;
    for (auto [a, b] : repairs) named = named || a == p.source[0] || b == p.target[0];
    if (!named) out.push_back({p.source[0], p.target[0]});
  }
  return out;
}

/// Whether `after` moved a limb that `repairs` does not name: one of
/// otherLimbPairs(before) is gone.
bool movesOtherLimbs(const CorrSkeleton& s, const CorrSkeleton& d,
                     const std::vector<BonePair>& before, const std::vector<BonePair>& after,
                     const std::vector<std::pair<int, int>>& repairs) {
  for (auto [a, b] : otherLimbPairs(s, d, before, repairs)) {
    const bool kept = std::any_of(after.begin(), after.end(), [&](const BonePair& q) {
      return oneToOne(q) && q.source.front() == a && q.target.front() == b;
    });
    if (!kept) return true;
  }
  return false;
}

}  // namespace

SkeletonCorrespondence correspondSkeletons(const Skeleton& source, double sourceHeight,
                                           const Skeleton& target, double targetHeight,
                                           const CostSettings& settings,
                                           const MatchConstraints& constraints,
                                           const CostOverride& override) {
  const CorrSkeleton s = normaliseSkeleton(source, sourceHeight, settings.normalise);
  const CorrSkeleton d = normaliseSkeleton(target, targetHeight, settings.normalise);
  // The body parts depend on the skeletons alone: read once for every solve below.
  std::optional<BodyPartAgreement> agreement;
  if (settings.bodyPartWeight > 0 && !override.pair)
    agreement = bodyPartAgreement(source, s, target, d);
  const BodyPartAgreement* parts = agreement ? &*agreement : nullptr;
  SkeletonCorrespondence out = solve(source, s, target, d, settings, constraints, override, parts);
  // Repairs: limbs both characters lose, tips lost beside a leaf, head chains one bone
  // off their head and, last, a head lost against one paired elsewhere, are forced into
  // the pairs the checks name and the rest re-solved, as a user's edits would be, unless
  // that moves another limb. Bones already forced are left alone. Like a user's pairs, a
  // repaired pair takes in no void run (the labels keep a Quaternius neck base, torso,
  // out of the head's pair: with runs joining, 14/21 | 50/110).
  MatchConstraints current = constraints;
  for (int round = 0; round < kRepairRounds && out.feasible && !override.pair; ++round) {
    std::vector<std::pair<int, int>> repairs;
    if (settings.repairLostLimbs)
      repairs = lostLimbs(source, s, target, d, out.pairs, settings.opposedSpokesStayApart);
    std::vector<char> usedS(source.size(), 0), usedD(target.size(), 0);
    for (auto [a, b] : current.pairs) usedS[a] = usedD[b] = 1;
    for (int a : current.sourceVoid) usedS[a] = 1;
    for (int b : current.targetVoid) usedD[b] = 1;
    const size_t limbRepairs = settings.repairLostLimbs ? repairs.size() : 0;
    if (settings.repairLostTips)
      for (auto t : lostTips(source, s, target, d, out.pairs)) repairs.push_back(t);
    std::vector<std::pair<int, int>> fresh;
    std::vector<char> freshLimb;  // per fresh repair: a limb's (not a tip's)
    // Takes the pairs of one repair, all of them or none when a bone is already used.
    auto take = [&](const std::vector<std::pair<int, int>>& group, bool limb) {
      if (std::any_of(group.begin(), group.end(),
                      [&](std::pair<int, int> p) { return usedS[p.first] || usedD[p.second]; }))
        return;
      for (auto [a, b] : group) {
        fresh.push_back({a, b});
        freshLimb.push_back(limb);
        usedS[a] = usedD[b] = 1;
      }
    };
    for (size_t r = 0; r < repairs.size(); ++r) take({repairs[r]}, r < limbRepairs);
    if (settings.repairHeadChains)  // a chain moves whole or not at all
      for (const auto& chain : shiftedHeadChains(source, s, target, d, out.pairs)) take(chain, false);
    if (fresh.empty() && settings.repairLostHeads)
      for (auto head : lostHeads(source, s, target, d, out.pairs)) take({head}, false);
    if (fresh.empty()) break;
    MatchConstraints more = current;
    more.pairs.insert(more.pairs.end(), fresh.begin(), fresh.end());
    if (settings.repairVoidsDisplacedPartners)
      for (size_t r = 0; r < fresh.size(); ++r) {
        if (!freshLimb[r]) continue;  // a tip's parent keeps its partner
        const auto [a, b] = fresh[r];
        const int pa = source.bones[a].parent, pb = target.bones[b].parent;
        if (pa < 0 || pb < 0) continue;
        for (int x : partnersOf(out.pairs, pa, true))
          if (target.bones[x].parent == pb && !usedD[x]) more.targetVoid.push_back(x), usedD[x] = 1;
        for (int x : partnersOf(out.pairs, pb, false))
          if (source.bones[x].parent == pa && !usedS[x]) more.sourceVoid.push_back(x), usedS[x] = 1;
      }
    SkeletonCorrespondence again = solve(source, s, target, d, settings, more, override, parts);
    const bool tipsOnly =
        std::none_of(freshLimb.begin(), freshLimb.end(), [](char limb) { return limb; });
    if (again.feasible && tipsOnly && settings.repairsPinOtherLimbs &&
        movesOtherLimbs(s, d, out.pairs, again.pairs, fresh)) {
      // The limbs a tip repair moved are held where they were and the rest solved again:
      // a head forced onto the head must not cost the arms their forelegs.
      for (auto [a, b] : otherLimbPairs(s, d, out.pairs, fresh))
        if (!usedS[a] && !usedD[b]) more.pairs.push_back({a, b}), usedS[a] = usedD[b] = 1;
      again = solve(source, s, target, d, settings, more, override, parts);
    }
    if (!again.feasible || movesOtherLimbs(s, d, out.pairs, again.pairs, fresh)) break;
    out = std::move(again);
    current = std::move(more);
  }
  if (parts && settings.satellitesMeetTheirParts && out.feasible)
    pairLostSatellites(source, s, target, d, *parts, constraints, out.pairs);
  return out;
}

}  // namespace charmix
