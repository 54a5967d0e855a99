#include "correspond/chain_grouping.h"

#include <algorithm>

#include "correspond/assignment.h"

namespace charmix {
namespace {

/// The void chains hanging directly under `node`: each starts at a void child and
/// continues while the current bone has exactly one child that is void too (Algorithm 1,
/// line 5: "each bone can have at most one child").
std::vector<std::vector<int>> voidChains(const CorrSkeleton& sk, int node,
                                         const std::vector<char>& isVoid) {
  std::vector<std::vector<int>> chains;
  for (int c : sk.nodes[node].children) {
    if (!isVoid[c]) continue;
    std::vector<int> chain{c};
    int cur = c;
    while (sk.nodes[cur].children.size() == 1 && isVoid[sk.nodes[cur].children[0]]) {
      cur = sk.nodes[cur].children[0];
      chain.push_back(cur);
    }
    chains.push_back(chain);
  }
  return chains;
}

}  // namespace

std::vector<BonePair> groupVoidChains(const CorrSkeleton& src, const CorrSkeleton& dst,
                                      const std::vector<std::pair<int, int>>& initial,
                                      const std::vector<double>& initialCost,
                                      const std::function<double(int, int)>& chainCost,
                                      const std::vector<int>& keepVoidSource,
                                      const std::vector<int>& keepVoidTarget,
                                      const ChainGroupingOptions& options) {
  // isVoid marks bones still free to group. The virtual roots are no pair of
  // corresponding bones, and the void "chains" under them are detached IK targets: they
  // are not grouped (grouping them measured worse: docs/correspondence.md).
  std::vector<char> voidS(src.bones + 1, 1), voidD(dst.bones + 1, 1);
  voidS[src.bones] = voidD[dst.bones] = 0;
  for (auto [s, d] : initial) voidS[s] = voidD[d] = 0;
  std::vector<char> keepS(src.bones + 1, 0), keepD(dst.bones + 1, 0);
  for (int s : keepVoidSource) keepS[s] = 1;
  for (int d : keepVoidTarget) keepD[d] = 1;
  // A kept-void bone is not free: it stops chains.
  std::vector<char> freeS(voidS), freeD(voidD);
  for (int i = 0; i < src.bones; ++i)
    if (keepS[i]) freeS[i] = 0;
  for (int i = 0; i < dst.bones; ++i)
    if (keepD[i]) freeD[i] = 0;

  std::vector<BonePair> ones, many;
  std::vector<std::pair<int, int>> work{{src.bones, dst.bones}};
  for (size_t k = 0; k < initial.size(); ++k) {
    ones.push_back({{initial[k].first}, {initial[k].second}, initialCost[k]});
    work.push_back(initial[k]);
  }
  for (size_t w = 0; w < work.size(); ++w) {  // grows: Algorithm 1 line 17 adds pairs
    auto [s, d] = work[w];
    if (s == src.bones) continue;
    auto sc = voidChains(src, s, freeS);
    auto dc = voidChains(dst, d, freeD);
    if (sc.empty() || dc.empty()) continue;
    // Two chains may pair only if the pairs already made lie below both or below neither:
    // a chain that ends above paired bones (the fox's Spine01 above Spine02 -> Shoulders)
    // must not take a chain beside them (the horse's Hips, Torso), or the bones below
    // would hang from it on one side and beside it on the other.
    auto fits = [&](int topS, int topD) {
      for (const std::vector<BonePair>* made : {&ones, &many})
        for (const BonePair& q : *made)
          if (src.inSubtree(q.source.front(), topS) != dst.inSubtree(q.target.front(), topD))
            return false;
      return true;
    };
    CostMatrix m(int(sc.size()), int(dc.size()));
    for (size_t i = 0; i < sc.size(); ++i)
      for (size_t j = 0; j < dc.size(); ++j)
        m.at(int(i), int(j)) = fits(sc[i][0], dc[j][0]) ? chainCost(sc[i][0], dc[j][0]) : kForbidden;
    std::vector<int> match;
    if (options.chainVoidCost) {
      std::vector<double> rv(sc.size()), cv(dc.size());
      for (size_t i = 0; i < sc.size(); ++i) rv[i] = options.chainVoidCost(sc[i][0], true);
      for (size_t j = 0; j < dc.size(); ++j) cv[j] = options.chainVoidCost(dc[j][0], false);
      match = solveWithVoid(m, rv, cv, false).rowToCol;
    } else {
      match = solveAssignment(m);  // line 8: linear_sum_assignment
    }
    for (size_t i = 0; i < sc.size(); ++i) {
      if (match[i] < 0 || m.at(int(i), match[i]) >= kForbidden) continue;
      // Pairs are chosen as Algorithm 1 chooses them, then opposed spokes are left void
      // (forbidding them up front would hand the fox's tail a hind leg instead).
      if (options.opposedSpokesStayVoid && opposedSpokes(src, sc[i][0], dst, dc[match[i]][0]))
        continue;
      std::vector<int> a = sc[i], b = dc[match[i]];
      for (int x : a) freeS[x] = voidS[x] = 0;
      for (int y : b) freeD[y] = voidD[y] = 0;
      // Lines 15–19: leading 1-to-1 pairs until one side has a single bone left.
      size_t n = std::min(a.size(), b.size()) - 1;
      for (size_t t = 0; t < n; ++t) {
        ones.push_back({{a[t]}, {b[t]}, -1});
        work.push_back({a[t], b[t]});
      }
      a.erase(a.begin(), a.begin() + n);
      b.erase(b.begin(), b.begin() + n);
      if (a.size() == 1 && b.size() == 1) {
        ones.push_back({a, b, -1});
        work.push_back({a[0], b[0]});
      } else {
        many.push_back({a, b, -1});
      }
    }
  }
  std::vector<BonePair> out = ones;
  out.insert(out.end(), many.begin(), many.end());
  if (options.absorbInteriorRuns || options.absorbRootRuns) {
    auto absorb = [&](const CorrSkeleton& sk, std::vector<char>& isVoid, const std::vector<char>& keep,
                      bool sourceSide) {
      std::vector<int> pairOf(sk.bones, -1);
      std::vector<char> fixedBone(sk.bones, 0);
      for (size_t k = 0; k < out.size(); ++k) {
        const BonePair& q = out[k];
        const bool fixed = q.source.size() == 1 && q.target.size() == 1 &&
                           std::find(options.fixedPairs.begin(), options.fixedPairs.end(),
                                     std::make_pair(q.source[0], q.target[0])) != options.fixedPairs.end();
        for (int b : sourceSide ? q.source : q.target) {
          if (fixed)
            fixedBone[b] = 1;  // a user's pair: nothing joins it
          else
            pairOf[b] = int(k);
        }
      }
      // Whether the bones below `w` form one chain down to a leaf.
      auto plainChainBelow = [&](int w) {
        for (; !sk.nodes[w].children.empty(); w = sk.nodes[w].children[0])
          if (sk.nodes[w].children.size() > 1) return false;
        return true;
      };
      // The void run from `start` down through single void children (not kept void).
      auto voidRun = [&](int start) {
        std::vector<int> run{start};
        int w = start;
        while (sk.nodes[w].children.size() == 1 && isVoid[sk.nodes[w].children[0]] &&
               !keep[sk.nodes[w].children[0]])
          run.push_back(w = sk.nodes[w].children[0]);
        return run;
      };
      // Puts `run` on top of the pair of the bone below its end, when that bone tops a
      // one-to-one or one-to-chain pair on this side (which stays one-to-chain).
      auto joinBelow = [&](const std::vector<int>& run) {
        const int below = sk.nodes[run.back()].children[0];
        if (isVoid[below] || pairOf[below] < 0) return;
        BonePair& pair = out[pairOf[below]];
        std::vector<int>& mine = sourceSide ? pair.source : pair.target;
        const std::vector<int>& other = sourceSide ? pair.target : pair.source;
        if (other.size() != 1 || mine.front() != below) return;
        mine.insert(mine.begin(), run.begin(), run.end());
        for (int b : run) isVoid[b] = 0;
        pair.cost = -1;
      };
      for (int v = 0; v < sk.bones && options.absorbInteriorRuns; ++v) {
        int p = sk.nodes[v].parent;
        if (!isVoid[v] || keep[v] || p >= sk.bones || isVoid[p] || (pairOf[p] < 0 && !fixedBone[p]))
          continue;
        // A parent paired by the user (or the repair) takes nothing, so a run below it
        // joins the pair below: the fox's forearm takes the horse's FrontUpLeg above
        // FrontLowLeg when its upper arm is forced onto FrontLeg (left void, the knee
        // bridge shrank and the leg came apart at t = 0.8: 5 pieces, now 2).
        const bool parentFixed = fixedBone[p];
        const std::vector<int> run = voidRun(v);
        const size_t ends = sk.nodes[run.back()].children.size();
        if (ends == 0) continue;  // ends in a leaf
        if (ends >= 2 && (!options.absorbForkRuns || parentFixed)) continue;
        if (ends == 1 && (sk.nodes[p].children.size() != 1 || parentFixed)) {
          // Except a run on the midline with more volume than the bone below it: that is
          // body, not the top of what hangs below (the Quaternius Shoulders, the neck
          // base above a thin Neck, which the labels keep with the torso). It stays void
          // (with the repairs, then off by default: 15/21 | 58/110 -> 16/21 | 62/110; the others
          // paired every bone as before on the 90 pairs of the ten characters other than the
          // spider).
          if (sk.nodes[p].children.size() != 1 && sideOfMidline(sk, run[0]) == 0) {
            double bulk = 0;
            for (int b : run) bulk += sk.nodes[b].volumeShare;
            // Only above a plain chain: a run above a fork is spine (CesiumMan's
            // torso_joint_2, bulkier than torso_joint_3 which holds its neck and arms).
            if (bulk > sk.nodes[sk.nodes[run.back()].children[0]].volumeShare &&
                (!options.spineRunsJoinBelow || plainChainBelow(run.back())))
              continue;
            // Nor does a run hanging from the body root above a plain chain (the cow's
            // Shoulders above Neck and Head, thinner than its Neck): a spoke of a hub
            // body, not a neck. A run above a fork (the Quaternius knight's Hips above
            // Abdomen, Torso and the arms) is spine and joins the pair below.
            if (options.bodySpokesStayVoid && p == sk.bodyRoot && plainChainBelow(run.back()))
              continue;
          }
          // The parent forks (the knight's Body: Hips and both legs): the run cannot join
          // its pair without limbs hanging from the middle of a chain, so it joins the
          // pair below, which then starts one-to-chain at the fork (Hips, Abdomen ->
          // CesiumMan's torso_joint_2). Left void, the bridge grows from nothing and the
          // in-between splits there.
          joinBelow(run);
          continue;
        }
        // A run down to a fork (the spine a flattened fork skipped: the knight's Hips,
        // Abdomen, Torso between Body and its neck and arms) has no one pair below it:
        // it joins the parent's pair, the limbs of both forks hanging from that chain.
        BonePair& pair = out[pairOf[p]];
        std::vector<int>& mine = sourceSide ? pair.source : pair.target;
        const std::vector<int>& other = sourceSide ? pair.target : pair.source;
        if (other.size() != 1 || mine.back() != p) continue;  // must stay one-to-chain
        if (options.bulkySpokesLeavePairs && mine.size() == 1 &&
            sk.nodes[p].parent == sk.bodyRoot && sideOfMidline(sk, p) == 0 && ends == 1 &&
            plainChainBelow(p)) {
          // A body spoke bulkier than the neck and head below it is body: the run takes
          // its place in the pair and it stays void, as it would if it were the run.
          double below = 0;
          for (int w = run[0];; w = sk.nodes[w].children[0]) {
            below += sk.nodes[w].volumeShare;
            if (sk.nodes[w].children.empty()) break;
          }
          if (sk.nodes[p].volumeShare > below) {
            mine = run;
            for (int r : run) isVoid[r] = 0, pairOf[r] = pairOf[p];
            isVoid[p] = 1;
            pairOf[p] = -1;
            pair.cost = -1;
            continue;
          }
        }
        for (int r : run) {
          mine.push_back(r);
          isVoid[r] = 0;
        }
        pair.cost = -1;
      }
      // A run above the body: from a void root through single children to a paired bone
      // that tops a one-to-one or one-to-chain pair.
      for (int r : sk.nodes[sk.bones].children) {
        if (!options.absorbRootRuns || !isVoid[r] || keep[r]) continue;
        const std::vector<int> run = voidRun(r);
        if (sk.nodes[run.back()].children.size() != 1) continue;  // a leaf or a fork: not above a pair
        joinBelow(run);
      }
    };
    absorb(src, voidS, keepS, true);
    absorb(dst, voidD, keepD, false);
  }
  for (int i = 0; i < src.bones; ++i)
    if (voidS[i]) out.push_back({{i}, {}, -1});
  for (int i = 0; i < dst.bones; ++i)
    if (voidD[i]) out.push_back({{}, {i}, -1});
  return out;
}

}  // namespace charmix
