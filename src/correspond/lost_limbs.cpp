#include "correspond/lost_limbs.h"

#include <algorithm>
#include <cmath>

#include "correspond/assignment.h"

namespace charmix {
namespace {

/// Limbs with heads further apart than this (rest heights) are not reported together.
constexpr double kFarthest = 0.6;
/// Nor limbs whose longest chains differ by more than this factor.
constexpr double kLengthRatio = 2.5;
/// A lost tip is repaired only when its share of its character's part vertices is at
/// least this times the leaf's share of its own: a head for a head, not a spider's pincer
/// for the fox's head. Measured (issue set | broad set, with both repairs): 0.15 15/21 |
/// 57/110, 0.2 and 0.25 15/21 | 58/110 (93.9%), 0.35 15/21 | 56/110, 0.5 15/21 | 54/110.
constexpr double kTipShare = 0.25;

/// Per bone of one side: whether `pairs` send it to void.
std::vector<char> voidBones(int bones, const std::vector<BonePair>& pairs, bool sourceSide) {
  std::vector<char> v(bones, 0);
  for (const BonePair& p : pairs)
    if ((sourceSide ? p.target : p.source).empty())
      for (int b : sourceSide ? p.source : p.target) v[b] = 1;
  return v;
}

/// Per bone of one side: the index in `pairs` of its pair with the other side, or -1.
std::vector<int> pairOfBones(int bones, const std::vector<BonePair>& pairs, bool sourceSide) {
  std::vector<int> of(bones, -1);
  for (size_t k = 0; k < pairs.size(); ++k)
    if (!pairs[k].source.empty() && !pairs[k].target.empty())
      for (int b : sourceSide ? pairs[k].source : pairs[k].target) of[b] = int(k);
  return of;
}

struct Limb {
  int top;
  double length;  ///< the longest chain of the subtree, normalised
};

std::vector<Limb> voidLimbs(const Skeleton& sk, const CorrSkeleton& c,
                            const std::vector<char>& isVoid) {
  const int n = sk.size();
  std::vector<char> allVoid(n, 0);
  std::vector<double> longest(n, 0);
  for (int i = n - 1; i >= 0; --i) {  // parents precede children
    bool all = isVoid[i];
    for (int ch : sk.bones[i].children) all = all && allVoid[ch];
    allVoid[i] = all;
    longest[i] += c.nodes[i].length;
    if (const int p = sk.bones[i].parent; p >= 0) longest[p] = std::max(longest[p], longest[i]);
  }
  std::vector<Limb> limbs;
  for (int i = 0; i < n; ++i) {
    const int p = sk.bones[i].parent;
    if (p < 0 || c.bodyRoot < 0 || !c.inSubtree(p, c.bodyRoot) || isVoid[p] || !allVoid[i] ||
        c.nodes[i].subtreeVertices == 0)
      continue;
    if (c.hangsFromFork(i)) limbs.push_back({i, longest[i]});
  }
  return limbs;
}

}  // namespace

std::vector<std::pair<int, int>> lostLimbs(const Skeleton& source, const CorrSkeleton& S,
                                           const Skeleton& target, const CorrSkeleton& D,
                                           const std::vector<BonePair>& pairs, bool opposedApart) {
  const std::vector<int> pairOfS = pairOfBones(source.size(), pairs, true);
  const std::vector<int> pairOfD = pairOfBones(target.size(), pairs, false);
  const std::vector<Limb> a = voidLimbs(source, S, voidBones(source.size(), pairs, true));
  const std::vector<Limb> b = voidLimbs(target, D, voidBones(target.size(), pairs, false));
  if (a.empty() || b.empty()) return {};
  auto atOrAbove = [](const Skeleton& sk, int x, int y) { return x == y || sk.isAncestor(x, y); };
  // Pair k lies at or above pair l in both hierarchies.
  auto pairAbove = [&](int k, int l) {
    return atOrAbove(source, pairs[k].source.front(), pairs[l].source.front()) &&
           atOrAbove(target, pairs[k].target.front(), pairs[l].target.front());
  };
  CostMatrix m(int(a.size()), int(b.size()));
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j) {
      const Vec3 x = S.nodes[a[i].top].headInSpineFrame, y = D.nodes[b[j].top].headInSpineFrame;
      const int ps = pairOfS[source.bones[a[i].top].parent];
      const int pd = pairOfD[target.bones[b[j].top].parent];
      const double ratio =
          std::max(a[i].length, b[j].length) / std::max(1e-9, std::min(a[i].length, b[j].length));
      const bool ok = ps >= 0 && pd >= 0 && sideOfZone(x.x) == sideOfZone(y.x) &&
                      sideOfZone(x.y) == sideOfZone(y.y) && length(x - y) <= kFarthest &&
                      ratio <= kLengthRatio && (pairAbove(ps, pd) || pairAbove(pd, ps)) &&
                      !(opposedApart && opposedSpokes(S, a[i].top, D, b[j].top));
      m.at(int(i), int(j)) = ok ? length(x - y) : kForbidden;
    }
  const VoidAssignment r = solveWithVoid(m, std::vector<double>(a.size(), kFarthest),
                                         std::vector<double>(b.size(), kFarthest), false);
  std::vector<std::pair<int, int>> out;
  for (size_t i = 0; i < a.size(); ++i)
    if (r.rowToCol[i] >= 0 && m.at(int(i), r.rowToCol[i]) < kForbidden)
      out.push_back({a[i].top, b[r.rowToCol[i]].top});
  return out;
}

std::vector<std::pair<int, int>> lostTips(const Skeleton& source, const CorrSkeleton& S,
                                          const Skeleton& target, const CorrSkeleton& D,
                                          const std::vector<BonePair>& pairs) {
  const std::vector<char> voidS = voidBones(source.size(), pairs, true);
  const std::vector<char> voidD = voidBones(target.size(), pairs, false);
  // The tip of the void chain below `b`, or -1 when b has no children or they are not a
  // single void chain.
  auto tipBelow = [](const Skeleton& sk, const std::vector<char>& isVoid, int b) {
    int cur = b;
    while (!sk.bones[cur].children.empty()) {
      if (sk.bones[cur].children.size() != 1) return -1;
      cur = sk.bones[cur].children[0];
      if (!isVoid[cur]) return -1;
    }
    return cur == b ? -1 : cur;
  };
  auto vertices = [](const Skeleton& sk) {
    double total = 0;
    for (const Bone& b : sk.bones) total += b.partVertices;
    return total;
  };
  const double totalS = vertices(source), totalD = vertices(target);
  // Bone i's share of its character's part vertices.
  auto share = [](const Skeleton& sk, double total, int i) {
    return total > 0 ? sk.bones[i].partVertices / total : 0.0;
  };
  std::vector<std::pair<int, int>> out;
  for (const BonePair& p : pairs) {
    if (p.source.size() != 1 || p.target.size() != 1) continue;
    const int s = p.source[0], d = p.target[0];
    if (sideOfMidline(S, s) != 0 || sideOfMidline(D, d) != 0) continue;
    if (source.bones[s].children.empty()) {
      const int t = tipBelow(target, voidD, d);
      if (t >= 0 && target.bones[t].partVertices > target.bones[d].partVertices &&
          share(target, totalD, t) >= kTipShare * share(source, totalS, s))
        out.push_back({s, t});
    } else if (target.bones[d].children.empty()) {
      const int t = tipBelow(source, voidS, s);
      if (t >= 0 && source.bones[t].partVertices > source.bones[s].partVertices &&
          share(source, totalS, t) >= kTipShare * share(target, totalD, d))
        out.push_back({t, d});
    }
  }
  return out;
}

std::vector<std::vector<std::pair<int, int>>> shiftedHeadChains(
    const Skeleton& source, const CorrSkeleton& S, const Skeleton& target, const CorrSkeleton& D,
    const std::vector<BonePair>& pairs) {
  // Per bone of each side: its one-to-one partner, or -1.
  std::vector<int> toTarget(source.size(), -1), toSource(target.size(), -1);
  for (const BonePair& p : pairs)
    if (p.source.size() == 1 && p.target.size() == 1) {
      toTarget[p.source[0]] = p.target[0];
      toSource[p.target[0]] = p.source[0];
    }
  std::vector<std::vector<std::pair<int, int>>> out;
  // `leafSide` holds the head; `other` the part-less bone paired with it.
  auto scan = [&](const Skeleton& leafSide, const CorrSkeleton& leafNorm,
                  const std::vector<int>& toOther, const Skeleton& other,
                  const std::vector<int>& toLeafSide, bool leafSideIsTarget) {
    for (int y = 0; y < leafSide.size(); ++y) {
      const Bone& head = leafSide.bones[y];
      if (!head.children.empty() || head.partVertices == 0 || sideOfMidline(leafNorm, y) != 0)
        continue;
      const int x = toOther[y];
      if (x < 0 || other.bones[x].partVertices != 0) continue;
      int up = other.bones[x].parent, below = y;
      if (up < 0 || other.bones[up].partVertices == 0) continue;
      std::vector<std::pair<int, int>> chain;
      for (; up >= 0; up = other.bones[up].parent) {
        const int partner = toLeafSide[up];
        if (partner < 0 || partner != leafSide.bones[below].parent ||
            leafSide.bones[partner].children.size() != 1)
          break;
        chain.push_back(leafSideIsTarget ? std::make_pair(up, below) : std::make_pair(below, up));
        below = partner;
      }
      if (!chain.empty()) out.push_back(chain);
    }
  };
  scan(target, D, toSource, source, toTarget, true);
  scan(source, S, toTarget, target, toSource, false);
  return out;
}

int headTip(const Skeleton& sk, const CorrSkeleton& c) {
  int best = -1;
  if (c.bodyRoot < 0) return best;
  for (int i = 0; i < sk.size(); ++i) {
    const Bone& b = sk.bones[i];
    if (!b.children.empty() || b.partVertices == 0 || sideOfMidline(c, i) != 0 || i == c.bodyRoot ||
        !c.inSubtree(i, c.bodyRoot) || c.nodes[i].headInSpineFrame.y <= c.limbCentre)
      continue;
    if (best < 0 || b.partVertices > sk.bones[best].partVertices) best = i;
  }
  return best;
}

std::vector<std::pair<int, int>> lostHeads(const Skeleton& source, const CorrSkeleton& S,
                                           const Skeleton& target, const CorrSkeleton& D,
                                           const std::vector<BonePair>& pairs) {
  const int hs = headTip(source, S), hd = headTip(target, D);
  if (hs < 0 || hd < 0) return {};
  const std::vector<int> pairOfS = pairOfBones(source.size(), pairs, true);
  const std::vector<int> pairOfD = pairOfBones(target.size(), pairs, false);
  const bool oneLost = (pairOfS[hs] < 0) != (pairOfD[hd] < 0);
  return oneLost ? std::vector<std::pair<int, int>>{{hs, hd}} : std::vector<std::pair<int, int>>{};
}

}  // namespace charmix
