#include "correspond/body_plan.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "correspond/satellites.h"

namespace charmix {
namespace {

/// A bone of a limb's main chain at least this share of the chain's longest bone is one
/// of the limb's long bones (upper arm, forearm, thigh, shin, a horse's cannon); the end
/// (hand, foot, hoof) begins after the last of them.
constexpr double kLongBone = 0.7;
/// A limb whose longest path is under this share of the longest limb's, hanging beyond
/// the forks the large limbs hang from, is the head's (ears, pincers, antennae).
constexpr double kHeadPartLimb = 0.35;
/// A limb end this close to the floor (in rest heights) stands on it.
constexpr double kFloor = 0.05;
/// How near (in rest heights) a limb's mirror image must lie to a bone of the other side.
constexpr double kMirror = 0.1;
/// A standing limb's end (a foot, a hoof) begins at the first bone whose head lies this
/// near the floor (in rest heights).
constexpr double kAnkle = 0.12, kAnkleShare = 0.3;
/// A lying body's end: the bones this far (in rest heights) from its extreme.
constexpr double kEndReach = 0.3;
/// One end is clearly the head when it holds this many times the other's mass.
constexpr double kClearEnd = 2;
/// A midline bone off the trunk, with no limb below it, is a tail when its part is
/// thinner than this share of the trunk's or lies this far behind the hind limbs.
constexpr double kTailWidth = 0.5, kTailBehind = 0.25;

std::string sided(const std::string& stem, int side) { return stem + (side > 0 ? ".L" : ".R"); }

}  // namespace

std::vector<int> bodyParents(const Skeleton& sk, const CorrSkeleton& c) {
  const int n = sk.size();
  const int root = c.bodyRoot;
  std::vector<int> parent(n, -1);
  if (root < 0) return parent;
  for (int i = 0; i < n; ++i) parent[i] = i == root ? -1 : sk.bones[i].parent;
  {
    // Nearest first, each to the nearest bone of the tree grown so far: a foot on an IK
    // bone beside a leg that is itself beside the body hangs from that leg's shin.
    std::vector<char> inTree(n, 0);
    for (int i = 0; i < n; ++i)
      for (int p = i; p >= 0; p = sk.bones[p].parent)
        if (p == root) inTree[i] = 1;
    std::vector<int> pending;
    for (auto [top, at] : satellites(sk, c).tops) pending.push_back(top);
    auto subtreeOf = [&](int top) {
      std::vector<int> out{top};
      for (size_t k = 0; k < out.size(); ++k)
        for (int ch : sk.bones[out[k]].children) out.push_back(ch);
      return out;
    };
    while (!pending.empty()) {
      size_t best = 0;
      int bestAt = root;
      double bestDistance = 1e300;
      for (size_t k = 0; k < pending.size(); ++k)
        for (int j = 0; j < n; ++j) {
          if (!inTree[j]) continue;
          const double d = segmentDistance(sk.bones[pending[k]].head, sk.bones[j].head,
                                           sk.bones[j].tail);
          if (d < bestDistance) bestDistance = d, best = k, bestAt = j;
        }
      parent[pending[best]] = bestAt;
      for (int i : subtreeOf(pending[best])) inTree[i] = 1;
      pending.erase(pending.begin() + best);
    }
  }
  return parent;
}

std::vector<std::string> inferBodyParts(const Skeleton& sk, const CorrSkeleton& c) {
  const int n = sk.size();
  std::vector<std::string> part(n, "spine");
  if (c.bodyRoot < 0) {
    for (int i = 0; i < n; ++i) part[i] = sk.bones[i].partVertices > 0 ? "spine" : "helper";
    return part;
  }
  const int root = c.bodyRoot;
  std::vector<char> above(n, 0);
  for (int p = sk.bones[root].parent; p >= 0; p = sk.bones[p].parent) above[p] = 1;
  const std::vector<int> parent = bodyParents(sk, c);
  std::vector<std::vector<int>> kids(n);
  for (int i = 0; i < n; ++i)
    if (!above[i] && parent[i] >= 0) kids[parent[i]].push_back(i);
  std::vector<int> order{root};  // pre-order from the body root
  for (size_t k = 0; k < order.size(); ++k)
    for (int ch : kids[order[k]]) order.push_back(ch);

  // Path length down (and the same over bones with geometry), lowest point.
  std::vector<double> longest(n, 0), solidLongest(n, 0), lowest(n, 1e300);
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    const int i = *it;
    const CorrSkeleton::Node& nd = c.nodes[i];
    longest[i] += nd.length;
    if (sk.bones[i].partVertices > 0) solidLongest[i] += nd.length;
    lowest[i] = std::min({lowest[i], nd.head.y, nd.head.y + nd.worldDirection.y * nd.length});
    if (parent[i] >= 0) {
      longest[parent[i]] = std::max(longest[parent[i]], longest[i]);
      solidLongest[parent[i]] = std::max(solidLongest[parent[i]], solidLongest[i]);
      lowest[parent[i]] = std::min(lowest[parent[i]], lowest[i]);
    }
  }
  double floor = 1e300;
  for (int i = 0; i < n; ++i) floor = std::min(floor, c.nodes[i].head.y);
  floor = std::min(floor, lowest[root]);

  // The body's own frame (a rig may sit off its root's axis): the midline (below) and the
  // body axis along the midline geometry's principal direction (up for a standing body,
  // along it for a lying one). Heads and tails in normalised world coordinates.
  std::vector<Vec3> head(n), tail(n), mid(n);
  for (int i = 0; i < n; ++i) {
    head[i] = c.nodes[i].head;
    const Vec3 d = sk.bones[i].tail - sk.bones[i].head;
    tail[i] = head[i] + (length(d) > 0 ? normalize(d) : Vec3{}) * c.nodes[i].length;
    mid[i] = (head[i] + tail[i]) * 0.5;
  }
  // The midline: the median of the middles of the bones with geometry, one vote each (a
  // vertex-weighted mean follows a head turned aside).
  double x0 = 0;
  {
    std::vector<double> xs;
    for (int i : order)
      if (sk.bones[i].partVertices > 0) xs.push_back(mid[i].x);
    if (!xs.empty()) {
      std::nth_element(xs.begin(), xs.begin() + xs.size() / 2, xs.end());
      x0 = xs[xs.size() / 2];
    }
  }
  // A limb leaves the midline and has a mirror image on the other side; a tail or a
  // neck curved aside in the rest pose has none.
  auto mirrored = [&](Vec3 p, int side) {
    const Vec3 m{2 * x0 - p.x, p.y, p.z};
    for (int j : order)
      for (Vec3 q : {head[j], mid[j], tail[j]})
        if (sideOfZone(q.x - x0) == -side && length(q - m) < kMirror) return true;
    return false;
  };
  auto lateral = [&](int i) {
    const double x = mid[i].x - x0;
    const int s = sideOfZone(x);
    if (s == 0) return 0.0;
    for (Vec3 p : {head[i], mid[i], tail[i]})
      if (sideOfZone(p.x - x0) == s && mirrored(p, s)) return x;
    return 0.0;
  };
  // Limbs: subtrees whose first bone leaves the midline.
  std::vector<int> limbOf(n, -1), side(n, 0), tops;
  for (int i : order) {
    side[i] = i == root ? 0 : sideOfZone(lateral(i));
    if (parent[i] >= 0 && limbOf[parent[i]] >= 0) {
      limbOf[i] = limbOf[parent[i]];
    } else if (side[i] != 0) {
      limbOf[i] = i;
      tops.push_back(i);
    }
  }
  std::vector<int> midline;  // midline bones with geometry
  for (int i : order)
    if (limbOf[i] < 0 && sk.bones[i].partVertices > 0) midline.push_back(i);
  double longestLimb = 0;
  for (int t : tops) longestLimb = std::max(longestLimb, solidLongest[t]);
  auto large = [&](int t) { return solidLongest[t] >= kHeadPartLimb * longestLimb; };
  Vec3 axis{0, 1, 0};
  {
    double syy = 0, szz = 0, syz = 0, my = 0, mz = 0;
    for (int i : midline) my += mid[i].y, mz += mid[i].z;
    if (!midline.empty()) my /= midline.size(), mz /= midline.size();
    for (int i : midline)
      for (Vec3 p : {head[i], tail[i]}) {
        const double y = p.y - my, z = p.z - mz;
        syy += y * y, szz += z * z, syz += y * z;
      }
    // Principal direction of [[syy, syz], [syz, szz]].
    const double angle = 0.5 * std::atan2(2 * syz, syy - szz);
    const Vec3 a{0, std::cos(angle), std::sin(angle)};
    if (std::abs(a.z) > std::abs(a.y)) {
      // Lying: the head end is the one with more mass near it, ten times more for each
      // small limb (an ear, a pincer) hanging there.
      auto endScore = [&](Vec3 dir) {
        double far = -1e300;
        for (int i : midline) far = std::max(far, dot(tail[i], dir));
        double mass = 0;
        for (int i : midline)
          if (dot(mid[i], dir) > far - kEndReach) mass += sk.bones[i].partVertices;
        for (int t : tops)
          if (!large(t) && parent[t] >= 0 && dot(mid[parent[t]], dir) > far - kEndReach)
            mass *= 10;
        return mass;
      };
      // Without a clear difference, the normalised skeleton's own body axis decides (it
      // points at the end with the highest head).
      const Vec3 z{0, 0, 1};
      const double front = endScore(z), back = endScore(-z);
      double spine = 0;
      for (int i = 0; i < n; ++i) spine += c.nodes[i].headInSpineFrame.y * head[i].z;
      if (front >= kClearEnd * back) axis = z;
      else if (back >= kClearEnd * front) axis = -z;
      else axis = spine >= 0 ? z : -z;
    }
  }
  std::vector<double> along(n);
  for (int i = 0; i < n; ++i) along[i] = dot(mid[i], axis);
  int headEnd = root;
  double reach = -1e300;
  for (int i : midline) {
    const double u = std::max(dot(head[i], axis), dot(tail[i], axis));
    if (u > reach) reach = u, headEnd = i;
  }
  std::vector<int> path;  // body root .. head end
  for (int p = headEnd; p >= 0; p = parent[p]) path.push_back(p);
  std::reverse(path.begin(), path.end());
  std::vector<int> onPath(n, -1);
  for (size_t k = 0; k < path.size(); ++k) onPath[path[k]] = int(k);
  // The path index a midline bone branches from.
  auto branchIndex = [&](int i) {
    while (i >= 0 && onPath[i] < 0) i = parent[i];
    return i >= 0 ? onPath[i] : 0;
  };

  int lastLargeFork = -1;  // the furthest path index a large limb hangs from
  for (int t : tops)
    if (large(t)) lastLargeFork = std::max(lastLargeFork, branchIndex(parent[t]));
  std::vector<char> headLimb(n, 0);
  int foreFork = 0;
  for (int t : tops) {
    const int k = branchIndex(parent[t]);
    headLimb[t] = !large(t) && k > std::max(lastLargeFork, 0);
    if (!headLimb[t]) foreFork = std::max(foreFork, k);
  }
  const int last = int(path.size()) - 1;
  int headAt = last;
  if (foreFork < last) {
    double biggest = -1;
    for (int k = foreFork + 1; k <= last; ++k)  // the head holds the most vertices (detail)
      if (sk.bones[path[k]].partVertices > biggest) biggest = sk.bones[path[k]].partVertices, headAt = k;
  } else if (last > 0) {
    foreFork = last - 1;  // the limbs hang from the head itself
  }
  for (int k = 0; k <= last; ++k)
    part[path[k]] = k <= foreFork ? "spine" : k < headAt ? "neck" : "head";

  // Midline branches off the path: the jaw off the head, tails off the trunk behind the
  // hind limbs (bones the hind limbs hang from, or above them, stay trunk).
  std::vector<char> carriesLimb(n, 0);
  for (int t : tops)
    if (!headLimb[t])
      for (int p = parent[t]; p >= 0 && onPath[p] < 0; p = parent[p]) carriesLimb[p] = 1;
  const double height = c.height;  // world units per normalised unit
  auto width = [&](int i) {
    const Bone& b = sk.bones[i];
    return b.part.empty() ? 0.0 : std::max(b.part.extents().x, b.part.extents().z) / height;
  };
  double trunkWidth = 0, hindmost = 1e300;
  for (int k = 0; k <= std::min(foreFork, last); ++k) trunkWidth = std::max(trunkWidth, width(path[k]));
  for (int t : tops)
    if (!headLimb[t]) hindmost = std::min(hindmost, along[t]);
  for (int i : order) {
    if (limbOf[i] >= 0 || onPath[i] >= 0) continue;
    const int k = branchIndex(i);
    const int p = parent[i];
    // Behind the hind limbs only a branch's first bone can be trunk (a rump): what hangs
    // below it is tail.
    const bool afterTail = p >= 0 && limbOf[p] < 0 && onPath[p] < 0 && !carriesLimb[p] &&
                           (part[p] == "tail" || (part[p] == "spine" && along[i] < hindmost));
    if (k >= headAt && headAt > foreFork) part[i] = "jaw";
    else if (k > foreFork) part[i] = "neck";
    else if (carriesLimb[i]) part[i] = "spine";
    else if (afterTail || sk.bones[i].partVertices == 0) part[i] = afterTail ? "tail" : part[p];
    else
      part[i] = width(i) < kTailWidth * trunkWidth || along[i] < hindmost - kTailBehind
                    ? "tail" : "spine";
  }

  // Fore and hind: on each side, the limbs hanging further along the body axis first;
  // a side's only limb is fore unless it stands on the floor.
  // A limb stands when it hangs down to the floor; a side's only limb is a leg if it does
  // and hangs from the lower half of the body.
  auto stands = [&](int t) {
    return lowest[t] - floor < kFloor && head[t].y - lowest[t] > 0.5 * longest[t];
  };
  // Whether a limb hangs from the trunk's half at the head end.
  double lowU = 1e300, highU = -1e300;
  for (int k = 0; k <= std::min(foreFork, last); ++k)
    for (Vec3 p : {head[path[k]], tail[path[k]]})
      lowU = std::min(lowU, dot(p, axis)), highU = std::max(highU, dot(p, axis));
  auto upperHalf = [&](int t) { return dot(head[t], axis) > 0.5 * (lowU + highU); };
  std::vector<double> centre(n, 0);  // a limb's middle along the body axis
  {
    std::vector<double> sum(n, 0), count(n, 0);
    for (int i = 0; i < n; ++i)
      if (limbOf[i] >= 0) sum[limbOf[i]] += along[i], count[limbOf[i]] += 1;
    for (int t : tops) centre[t] = sum[t] / count[t];
  }
  std::vector<std::string> stemOf(n);
  for (int s : {-1, 1}) {
    std::vector<int> mine;
    for (int t : tops)
      if (!headLimb[t] && side[t] == s) mine.push_back(t);
    std::sort(mine.begin(), mine.end(), [&](int a, int b) { return centre[a] > centre[b]; });
    const size_t fore =
        mine.size() == 1 ? (stands(mine[0]) && !upperHalf(mine[0]) ? 0 : 1) : (mine.size() + 1) / 2;
    for (size_t k = 0; k < mine.size(); ++k) {
      const bool isFore = k < fore;
      if (mine.size() > 2) {  // several limbs of a kind on a side: numbered front to back
        stemOf[mine[k]] = "leg" + std::to_string(std::min<size_t>(k + 1, 4));
        if (!isFore && k < 2) stemOf[mine[k]] = "leg3";
        if (isFore && k >= 2) stemOf[mine[k]] = "leg2";
      } else {
        stemOf[mine[k]] = isFore ? "arm" : "leg";
      }
    }
  }
  for (int t : tops) {
    std::vector<int> limb;  // the limb's bones, pre-order
    for (int i : order)
      if (limbOf[i] == t) limb.push_back(i);
    if (headLimb[t]) {
      for (int i : limb) part[i] = sided("ear", side[t]);
      continue;
    }
    const std::string& stem = stemOf[t];
    if (stem.rfind("leg", 0) == 0 && stem.size() == 4) {  // numbered: one tag per limb
      for (int i : limb) part[i] = sided(stem, side[t]);
      continue;
    }
    // The main chain follows the child with the longest path down.
    std::vector<int> chain{t};
    while (!kids[chain.back()].empty()) {
      const std::vector<int>& k = kids[chain.back()];
      chain.push_back(*std::max_element(
          k.begin(), k.end(), [&](int a, int b) { return longest[a] < longest[b]; }));
    }
    // The first fork into two branches with geometry: the digits hang below it.
    int fork = -1;
    for (size_t k = 0; k < chain.size() && fork < 0; ++k) {
      int solid = 0;
      for (int ch : kids[chain[k]]) solid += c.nodes[ch].subtreeVertices > 0;
      if (solid >= 2) fork = int(k);
    }
    // The long bones: at least kLongBone of the second longest before the fork (upper arm
    // and forearm, thigh and shin, a horse's three); the end begins after the last.
    const int upto = fork >= 0 ? fork : int(chain.size()) - 1;
    std::vector<double> lengths;
    for (int k = 0; k <= upto; ++k) lengths.push_back(c.nodes[chain[k]].length);
    std::sort(lengths.rbegin(), lengths.rend());
    const double second = lengths.size() > 1 ? lengths[1] : lengths[0];
    int endAt = upto + 1;  // first chain index of the end
    for (int k = upto; k >= 0; --k)
      if (c.nodes[chain[k]].length >= kLongBone * second) {
        endAt = k + 1;
        break;
      }
    if (stands(t))
      for (int k = 1; k <= upto; ++k)
        if (head[chain[k]].y - floor < std::min(kAnkle, kAnkleShare * (head[t].y - floor))) {
          endAt = std::min(endAt, k);
          break;
        }
    // A fork at a long bone (a forearm carrying palm bones) starts the end in each branch;
    // a fork after them is the hand itself.
    const bool forkIsEnd = fork >= 0 && fork >= endAt;
    const bool fore = stem == "arm";
    std::vector<int> level(n, 0);
    std::vector<int> chainIndex(n, -1);
    for (size_t k = 0; k < chain.size(); ++k) chainIndex[chain[k]] = int(k);
    for (int i : limb) {  // parents first
      const int k = chainIndex[i];
      const int p = parent[i];
      if (fork >= 0 && p >= 0 && chainIndex[p] == fork) {
        level[i] = forkIsEnd ? 2 : 1;  // a branch of the fork
      } else if (k >= 0 && (fork < 0 || k <= fork)) {
        level[i] = k >= endAt ? 1 : 0;
      } else {  // below a fork's branch: a digit
        level[i] = fork >= 0 ? 2 : level[p];
      }
    }
    static const char* foreStems[] = {"arm", "hand", "finger"};
    static const char* hindStems[] = {"leg", "foot", "toe"};
    for (int i : limb) part[i] = sided((fore ? foreStems : hindStems)[level[i]], side[t]);
  }
  for (int i = 0; i < n; ++i) {
    if (above[i]) part[i] = "spine";
    if (sk.bones[i].partVertices == 0) part[i] = "helper:" + part[i];
  }
  return part;
}

BoneTags bodyPartTags(const Skeleton& sk, const CorrSkeleton& c) {
  BoneTags t;
  const std::vector<std::string> parts = inferBodyParts(sk, c);
  for (int i = 0; i < sk.size(); ++i) t.tags[sk.bones[i].name] = parts[i];
  return t;
}

BodyPartAgreement bodyPartAgreement(const Skeleton& source, const CorrSkeleton& s,
                                    const Skeleton& target, const CorrSkeleton& d) {
  BodyPartAgreement a;
  a.sourceBones = source.size();
  a.targetBones = target.size();
  const BoneTags ts = bodyPartTags(source, s), td = bodyPartTags(target, d);
  const CorrespondenceLabels l = deriveLabels(ts, td);
  struct Side {
    std::vector<const LabelGroup*> group;  ///< null for a helper
    std::vector<std::string> name;         ///< the group, or a helper's part
  };
  auto sideOf = [](const Skeleton& sk, const BoneTags& tags,
                   const std::map<std::string, LabelGroup>& groups) {
    Side out;
    for (const Bone& b : sk.bones) {
      const std::string& tag = tags.tags.at(b.name);
      const bool helper = tag.rfind("helper", 0) == 0;
      out.group.push_back(helper ? nullptr : &groups.at(tag));
      out.name.push_back(helper ? (tag.size() > 7 ? tag.substr(7) : "") : tag);
    }
    return out;
  };
  const Side ss = sideOf(source, ts, l.sourceGroups), sd = sideOf(target, td, l.targetGroups);
  auto accepts = [](const LabelGroup* g, const std::string& other) {
    return !g || std::find(g->accept.begin(), g->accept.end(), other) != g->accept.end();
  };
  a.pairApart.assign(size_t(a.sourceBones) * a.targetBones, 0);
  for (int i = 0; i < a.sourceBones; ++i)
    for (int j = 0; j < a.targetBones; ++j)
      a.pairApart[size_t(i) * a.targetBones + j] =
          !(accepts(ss.group[i], sd.name[j]) && accepts(sd.group[j], ss.name[i]));
  auto keep = [](const Side& side) {
    std::vector<char> out;
    for (const LabelGroup* g : side.group)
      out.push_back(g && !g->voidOk && !g->accept.empty());
    return out;
  };
  a.sourceKeep = keep(ss);
  a.targetKeep = keep(sd);
  return a;
}

}  // namespace charmix
