#include "correspond/hierarchy_match.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "correspond/assignment.h"

namespace charmix {
namespace {
constexpr int kNoForce = -1, kForceVoid = -2;
}

HierarchyMatcher::HierarchyMatcher(const CorrSkeleton& source, const CorrSkeleton& target,
                                   const BoneCosts& costs, const MatchConstraints& constraints)
    : src_(source), dst_(target), costs_(costs), c_(constraints) {
  forcedS_.assign(src_.bones + 1, kNoForce);
  forcedD_.assign(dst_.bones + 1, kNoForce);
  for (auto [s, d] : c_.pairs) {
    forcedS_[s] = d;
    forcedD_[d] = s;
  }
  forbidden_ = c_.forbidden;
  std::sort(forbidden_.begin(), forbidden_.end());
  for (int s : c_.sourceVoid) forcedS_[s] = kForceVoid;
  for (int d : c_.targetVoid) forcedD_[d] = kForceVoid;
  // Xu et al.: a leaf goes to void at the leaf-to-void cost, a branch at the sum over
  // its children; a subtree holding a bone forced into a pair cannot go to void.
  auto voidCosts = [&](const CorrSkeleton& sk, const std::vector<int>& forced, bool fromSource) {
    std::vector<double> v(sk.bones + 1, 0);
    std::function<double(int)> rec = [&](int i) {
      double c = 0;
      if (sk.isLeaf(i)) {
        c = i < sk.bones ? costs_.leafToVoid(i, fromSource) : 0;
      } else {
        for (int ch : sk.nodes[i].children) c += rec(ch);
        if (costs_.settings().chargeSkippedBranches && i < sk.bones)
          c += costs_.leafToVoid(i, fromSource);
      }
      if (i < sk.bones && forced[i] >= 0) c = kForbidden;
      if (c > kForbidden) c = kForbidden;
      return v[i] = c;
    };
    rec(sk.virtualRoot());
    return v;
  };
  voidS_ = voidCosts(src_, forcedS_, true);
  voidD_ = voidCosts(dst_, forcedD_, false);
  auto allVoid = [](const CorrSkeleton& sk, const std::vector<int>& forced) {
    std::vector<char> v(sk.bones + 1, 0);
    for (int i = sk.bones - 1; i >= 0; --i) {  // children follow parents: reverse order
      bool all = forced[i] == kForceVoid;
      for (int ch : sk.nodes[i].children) all = all && v[ch];
      v[i] = all;
    }
    return v;
  };
  allVoidS_ = allVoid(src_, forcedS_);
  allVoidD_ = allVoid(dst_, forcedD_);
  memo_.resize(size_t(src_.bones + 1) * (dst_.bones + 1));
}

bool HierarchyMatcher::canPair(int a, int b) const {
  if (forcedS_[a] == kForceVoid || forcedD_[b] == kForceVoid) return false;
  if (std::binary_search(forbidden_.begin(), forbidden_.end(), std::make_pair(a, b))) return false;
  return (forcedS_[a] == kNoForce || forcedS_[a] == b) &&
         (forcedD_[b] == kNoForce || forcedD_[b] == a);
}

bool HierarchyMatcher::consistent(int a, int b) const {
  // Matching subtree a with subtree b must keep every forced pair either wholly inside
  // both subtrees or wholly outside them.
  for (auto [s, d] : c_.pairs)
    if (src_.inSubtree(s, a) != dst_.inSubtree(d, b)) return false;
  return true;
}

double HierarchyMatcher::assign(const std::vector<int>& X0, const std::vector<int>& Y0,
                                std::vector<std::pair<int, int>>* pairs, bool requirePair) {
  // Subtrees the user sent wholly to void take no part: their cost is fixed, and a set
  // left with nothing else needs no real pair.
  double fixed = 0;
  std::vector<int> X, Y;
  for (int x : X0) (allVoidS_[x] ? fixed += voidS_[x], void() : X.push_back(x));
  for (int y : Y0) (allVoidD_[y] ? fixed += voidD_[y], void() : Y.push_back(y));
  if (requirePair && (X.empty() || Y.empty()) && X.size() + Y.size() < X0.size() + Y0.size())
    requirePair = false;
  CostMatrix m(int(X.size()), int(Y.size()));
  std::vector<double> rv(X.size()), cv(Y.size());
  for (size_t i = 0; i < X.size(); ++i) {
    rv[i] = subtreeVoidCost(X[i], true);
    for (size_t j = 0; j < Y.size(); ++j) m.at(int(i), int(j)) = compute(X[i], Y[j]).cost;
  }
  for (size_t j = 0; j < Y.size(); ++j) cv[j] = subtreeVoidCost(Y[j], false);
  VoidAssignment r = solveWithVoid(m, rv, cv, requirePair);
  if (pairs) {
    pairs->clear();
    if (r.cost < kForbidden)
      for (size_t i = 0; i < X.size(); ++i)
        if (r.rowToCol[i] >= 0) pairs->push_back({X[i], Y[r.rowToCol[i]]});
  }
  return r.cost < kForbidden ? r.cost + fixed : kForbidden;
}

int HierarchyMatcher::forkBelow(const CorrSkeleton& sk, const std::vector<int>& forced, int c,
                                double* price) const {
  const bool fromSource = &sk == &src_;
  *price = 0;
  for (int cur = c;; cur = sk.nodes[cur].children[0]) {
    if (forced[cur] >= 0) return -1;  // a forced pair cannot be skipped
    *price += costs_.settings().flattenSkipFactor * costs_.skipToVoid(cur, fromSource) +
              costs_.skipPenalty();
    if (sk.nodes[cur].children.size() >= 2) return cur;
    if (sk.nodes[cur].children.empty()) return -1;
  }
}

double HierarchyMatcher::assignChildren(int a, int b, std::vector<std::pair<int, int>>* pairs) {
  const std::vector<int>& X0 = src_.nodes[a].children;
  const std::vector<int>& Y0 = dst_.nodes[b].children;
  const bool require = !costs_.settings().pairWithAllChildrenVoid;
  double best = assign(X0, Y0, pairs, require);
  if (!costs_.settings().flattenForks) return best;
  // Xu et al.'s recursion pairs a child subtree with one child subtree only, so a fox's
  // neck and forelegs (all under one spine bone) cannot meet a horse's neck and forelegs
  // (siblings under its body). Replacing a child by the children of its fork, at the
  // void price of the bones skipped, lets the sets align; hierarchy is still respected.
  struct Option { int index; int fork; double price; bool source; };
  std::vector<Option> options;
  for (size_t i = 0; i < X0.size(); ++i) {
    double price;
    int f = forkBelow(src_, forcedS_, X0[i], &price);
    if (f >= 0) options.push_back({int(i), f, price, true});
  }
  for (size_t j = 0; j < Y0.size(); ++j) {
    double price;
    int f = forkBelow(dst_, forcedD_, Y0[j], &price);
    if (f >= 0) options.push_back({int(j), f, price, false});
  }
  if (options.empty()) return best;
  // Every subset when few (exact over one level of forks); else none or all per side.
  std::vector<unsigned> masks;
  const size_t k = options.size();
  if (k <= 4) {
    for (unsigned m = 1; m < (1u << k); ++m) masks.push_back(m);
  } else {
    unsigned srcMask = 0, dstMask = 0;
    for (size_t i = 0; i < k; ++i) (options[i].source ? srcMask : dstMask) |= 1u << i;
    masks = {srcMask, dstMask, srcMask | dstMask};
  }
  std::vector<std::pair<int, int>> tmp;
  for (unsigned m : masks) {
    if (m == 0) continue;
    std::vector<int> X, Y;
    std::vector<char> expandX(X0.size(), 0), expandY(Y0.size(), 0);
    double price = 0;
    for (size_t i = 0; i < k; ++i)
      if (m & (1u << i)) {
        (options[i].source ? expandX : expandY)[options[i].index] = 1;
        price += options[i].price;
      }
    for (size_t i = 0; i < X0.size(); ++i) {
      if (!expandX[i]) { X.push_back(X0[i]); continue; }
      for (const Option& o : options)
        if (o.source && o.index == int(i))
          for (int g : src_.nodes[o.fork].children) X.push_back(g);
    }
    for (size_t j = 0; j < Y0.size(); ++j) {
      if (!expandY[j]) { Y.push_back(Y0[j]); continue; }
      for (const Option& o : options)
        if (!o.source && o.index == int(j))
          for (int g : dst_.nodes[o.fork].children) Y.push_back(g);
    }
    double c = assign(X, Y, &tmp, require);
    if (c < kForbidden) c += price;
    if (c < best) {
      best = c;
      if (pairs) *pairs = tmp;
    }
  }
  return best;
}

const HierarchyMatcher::Entry& HierarchyMatcher::compute(int a, int b) {
  Entry& e = entry(a, b);
  if (e.done) return e;
  e.done = true;
  e.cost = kForbidden;
  e.choice = Choice::None;
  if (!consistent(a, b)) return e;
  const bool leafA = src_.isLeaf(a), leafB = dst_.isLeaf(b);
  const bool voidA = a < src_.bones && forcedS_[a] < 0;  // a itself may go to void
  const bool voidB = b < dst_.bones && forcedD_[b] < 0;
  const bool virtualPair = a == src_.virtualRoot() && b == dst_.virtualRoot();
  std::vector<std::pair<int, int>> tmp;
  auto consider = [&](double cost, Choice choice) {
    if (cost < e.cost) {
      e.cost = cost;
      e.choice = choice;
      e.childPairs = tmp;
    }
  };
  if (virtualPair) {
    consider(assignChildren(a, b, &tmp), Choice::Pair);
    return e;
  }
  if (a == src_.virtualRoot() || b == dst_.virtualRoot()) return e;  // roots pair only together
  if (leafA && leafB) {
    tmp.clear();
    if (canPair(a, b)) consider(costs_.leafToLeaf(a, b), Choice::LeafLeaf);
    return e;
  }
  // A user may force a leaf onto a branch (or leafBranchPair allows it); the pair leaves
  // the branch's children void.
  auto forcedLeafBranch = [&]() {
    if (!(forcedS_[a] == b || (costs_.settings().leafBranchPair && canPair(a, b)))) return;
    tmp.clear();
    double c = costs_.leafToLeaf(a, b);
    for (int ch : src_.nodes[a].children) c += voidS_[ch];
    for (int ch : dst_.nodes[b].children) c += voidD_[ch];
    consider(c >= kForbidden ? kForbidden : c, Choice::Pair);
  };
  auto plus = [](double c, double extra) { return c >= kForbidden ? kForbidden : c + extra; };
  if (leafA) {  // leaf to branch: H({a}, children(b)), b to void
    if (voidB)
      consider(plus(assign({a}, dst_.nodes[b].children, &tmp),
                    skipCharge(b, false)),
               Choice::SkipTarget);
    forcedLeafBranch();
    return e;
  }
  if (leafB) {  // branch to leaf: H(children(a), {b}), a to void
    if (voidA)
      consider(plus(assign(src_.nodes[a].children, {b}, &tmp),
                    skipCharge(a, true)),
               Choice::SkipSource);
    forcedLeafBranch();
    return e;
  }
  // Branch to branch: the best of pairing a with b (plus supplement Eq. 2) or skipping
  // one of them (Xu et al.).
  if (canPair(a, b)) {
    double c = assignChildren(a, b, &tmp);
    if (c < kForbidden) c += costs_.branchTerm(a, b);
    const CostSettings& cs = costs_.settings();
    if (c < kForbidden && cs.branchPairsPayEqOne)
      c += cs.branchEqOneWeight * costs_.branchToBranch(a, b);
    consider(c, Choice::Pair);
  }
  const double skipA = skipCharge(a, true);
  const double skipB = skipCharge(b, false);
  if (voidA) consider(plus(assign(src_.nodes[a].children, {b}, &tmp), skipA), Choice::SkipSource);
  if (voidB) consider(plus(assign({a}, dst_.nodes[b].children, &tmp), skipB), Choice::SkipTarget);
  return e;
}

double HierarchyMatcher::skipCharge(int node, bool fromSource) const {
  const CorrSkeleton& sk = fromSource ? src_ : dst_;
  if (node >= sk.bones) return costs_.skipPenalty();
  double c = 0;
  if (costs_.settings().chargeSkippedBranches) c = costs_.skipToVoid(node, fromSource);
  return c + costs_.skipPenalty();
}

double HierarchyMatcher::subtreeCost(int a, int b) { return compute(a, b).cost; }

void HierarchyMatcher::readOut(int a, int b, HierarchyMatch& out) {
  const Entry& e = compute(a, b);
  if (e.choice == Choice::LeafLeaf || e.choice == Choice::Pair) {
    if (a < src_.bones && b < dst_.bones) {
      out.pairs.push_back({a, b});
      out.pairCost.push_back(e.cost);
    }
  }
  std::vector<std::pair<int, int>> children = e.childPairs;  // copy: recursion may rehash
  for (auto [x, y] : children) readOut(x, y, out);
}

HierarchyMatch HierarchyMatcher::solve() {
  HierarchyMatch out;
  const Entry& root = compute(src_.virtualRoot(), dst_.virtualRoot());
  out.totalCost = root.cost;
  if (root.cost >= kForbidden) {
    out.feasible = false;
    return out;
  }
  readOut(src_.virtualRoot(), dst_.virtualRoot(), out);
  return out;
}

}  // namespace charmix
