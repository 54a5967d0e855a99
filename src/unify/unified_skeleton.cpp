#include "unify/unified_skeleton.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <set>

#include "core/errors.h"
#include "io/correspondence_json.h"
#include "io/rig_json.h"

namespace charmix {

namespace {
/// The least extent of a mapping box along any axis: the box mapping divides by it.
double leastExtent(double restHeight) { return 1e-3 * std::max(restHeight, 1e-12); }
}  // namespace

Box mappingBox(const Bone& b, double restHeight) {
  const double minExtent = leastExtent(restHeight);
  Box box = b.part;
  if (!hasPartGeometry(b, restHeight)) {  // a thin box along the bone
    box.min = {0, 0, 0};
    box.max = {0, b.length, 0};
  }
  // The box starts at the bone's head, the joint the part hangs from, so that the mapping
  // takes joint to joint. The vertex box can start well below it: a low-poly shin's long
  // triangles reach the knee from vertices 0.56 of the way down the llama's lower leg,
  // and mapped from there onto the robot's lower arm (whose part starts at its elbow) the
  // in-between's knee opened (llama -> robot: 57 solid pieces over 11 steps of t, now 47;
  // 13 pairs of scripts/pieces-report: 278, now 260). Reaching the tail as well gained
  // on the fox -> horse (21 -> 13) but split the horse <-> mannequin ones (11 -> 12 each).
  if (hasPartGeometry(b, restHeight)) box.min.y = std::min(box.min.y, 0.0);
  for (int a = 0; a < 3; ++a) {
    double e = box.max[a] - box.min[a];
    if (e < minExtent) {
      double c = 0.5 * (box.max[a] + box.min[a]);
      box.min[a] = c - 0.5 * minExtent;
      box.max[a] = c + 0.5 * minExtent;
    }
  }
  return box;
}

namespace {

Box lerpBox(const Box& a, const Box& b, double t) {
  Box r;
  r.min = lerp(a.min, b.min, t);
  r.max = lerp(a.max, b.max, t);
  return r;
}

/// Geometry of a reference (bone or piece) in world space, and its box in the piece's
/// own frame (origin at the piece's head).
struct RefGeometry {
  Vec3 head, tail;
  Box ownBox;    // in the piece frame
  Box boneBox;   // in the whole bone's frame
};

RefGeometry refGeometry(const Skeleton& sk, const BoneRef& r, double restHeight) {
  const Bone& b = sk.bones[r.bone];
  Vec3 y = b.frame.col(1);
  RefGeometry g;
  g.head = b.head + y * (b.length * r.from);
  g.tail = b.head + y * (b.length * r.to);
  Box box = mappingBox(b, restHeight);
  if (r.from > 0 || r.to < 1) {  // split the box along y in the same proportion
    double y0 = box.min.y + (box.max.y - box.min.y) * r.from;
    double y1 = box.min.y + (box.max.y - box.min.y) * r.to;
    // A piece of no length (a zero-length bone's share) keeps the least extent.
    const double least = leastExtent(restHeight);
    if (y1 - y0 < least) y0 = 0.5 * (y0 + y1) - 0.5 * least, y1 = y0 + least;
    box.min.y = y0;
    box.max.y = y1;
  }
  g.boneBox = box;
  g.ownBox = box;
  g.ownBox.min.y -= b.length * r.from;
  g.ownBox.max.y -= b.length * r.from;
  return g;
}

/// Per-axis bounding-box mapping of a world point from one bone box to another (§7.1);
/// `from` and `to` are anything with a head and a frame (a character's or a unified bone).
/// Only the point's nearest point in `fromBox` is mapped; the rest of its offset is
/// carried rigidly at `outsideScale`: a linear map extrapolated past the box magnifies a
/// far joint by the box's stretch.
template <class From, class To>
Vec3 mapThroughBoxes(Vec3 p, const From& from, const Box& fromBox, const To& to, const Box& toBox,
                     double outsideScale) {
  Vec3 l = transpose(from.frame) * (p - from.head);
  Vec3 cf = fromBox.center(), ct = toBox.center(), ef = fromBox.extents(), et = toBox.extents();
  Vec3 m;
  for (int a = 0; a < 3; ++a) {
    const double q = std::clamp(l[a], fromBox.min[a], fromBox.max[a]);
    m[a] = ct[a] + (q - cf[a]) * et[a] / ef[a] + (l[a] - q) * outsideScale;
  }
  return to.head + to.frame * m;
}

Mat3 dampedTrack(const Mat3& parentFrame, Vec3 dir) {
  Vec3 from = parentFrame.col(1);
  Mat3 r = minimalRotation(from, dir, parentFrame.col(0)) * parentFrame;
  Vec3 x = r.col(0) - dir * dot(r.col(0), dir);
  x = normalize(length(x) > 1e-9 ? x : cross(dir, r.col(2)));
  return Mat3::fromCols(x, dir, cross(x, dir));
}

/// A unified bone's frame at t: each side's own bone frame turned onto the bone's
/// direction (a piece has its whole bone's frame), rolled about that direction from the
/// source's (t = 0) to the target's (t = 1); a virtual bone has its one side's. At either
/// end the frame is that character's, so a part's box, lerped axis by axis between the
/// two characters' bone frames, means the same there, and a pose carried in that frame
/// is the character's own. (Tracked from the unified parent instead, a bone that hangs
/// from a virtual bone or from another bone than on its own character came out rolled
/// about its axis at its own end: a horse's upper forelegs under a spider's leg bases
/// stood across their own boxes at t = 1.)
Mat3 frameAt(const UnifiedBone& k, Vec3 dir, const Skeleton& S, const Skeleton& D, double t,
             const Mat3& parentFrame, double noLength) {
  const bool hasS = !k.source.empty(), hasD = !k.target.empty();
  const Mat3 fs = hasS ? S.bones[k.source.bone].frame : Mat3{};
  const Mat3 fd = hasD ? D.bones[k.target.bone].frame : Mat3{};
  if (!(length(dir) > noLength)) {  // no direction of its own: the sides' frames, slerped
    if (!hasS && !hasD) return parentFrame;
    if (!hasD) return fs;
    if (!hasS) return fd;
    return toMat3(slerp(toQuat(fs), toQuat(fd), t));
  }
  dir = normalize(dir);
  if (!hasD) return dampedTrack(fs, dir);
  if (!hasS) return dampedTrack(fd, dir);
  const Mat3 a = dampedTrack(fs, dir), b = dampedTrack(fd, dir);
  const double roll = std::atan2(dot(cross(a.col(0), b.col(0)), dir), dot(a.col(0), b.col(0)));
  const double half = 0.5 * roll * t;
  const Quat q{dir.x * std::sin(half), dir.y * std::sin(half), dir.z * std::sin(half), std::cos(half)};
  return toMat3(q) * a;
}

}  // namespace

UnifiedSkeleton buildUnifiedSkeleton(const Correspondence& corr, const RigFile& src,
                                     const RigFile& dst, double t, const std::string& file) {
  const Skeleton& S = src.skeleton;
  const Skeleton& D = dst.skeleton;
  const double minExtS = leastExtent(src.height);
  const double minExtD = leastExtent(dst.height);

  // --- 1. bones and references, in pair order
  std::vector<UnifiedBone> made;
  std::vector<int> groupFirst;  // per made bone: index of the first bone of its pair
  std::set<std::string> used;
  auto uniqueName = [&](const std::string& base, const char* prefix) {
    std::string n = used.count(base) ? std::string(prefix) + base : base;
    for (int k = 2; used.count(n); ++k) n = std::string(prefix) + base + "#" + std::to_string(k);
    used.insert(n);
    return n;
  };
  for (size_t pi = 0; pi < corr.pairs.size(); ++pi) {
    const CorrespondencePair& p = corr.pairs[pi];
    std::vector<int> s, d;
    for (const auto& n : p.source) s.push_back(S.find(n));
    for (const auto& n : p.target) d.push_back(D.find(n));
    int first = static_cast<int>(made.size());
    // The single bone is split in proportion to the chain's lengths, except that a chain
    // bone with no part (a helper such as the fox's b_Root_00, 0.64 of its chain's length
    // and no vertex) takes only a sliver: the single bone's part belongs to the bones
    // that carry geometry, and a long helper would otherwise carry most of it.
    auto lengthsOf = [](const Skeleton& sk, const std::vector<int>& chain, double height) {
      bool anyPart = false;
      for (int b : chain) anyPart = anyPart || hasPartGeometry(sk.bones[b], height);
      std::vector<double> l;
      double sum = 0;
      for (int b : chain) {
        const bool sliver = anyPart && !hasPartGeometry(sk.bones[b], height);
        l.push_back(sliver ? 0 : std::max(sk.bones[b].length, 1e-12));
        sum += l.back();
      }
      double kept = 0;
      for (double& x : l) kept += x = std::max(x / sum, BoneRef::kSliverShare);
      for (double& x : l) x /= kept;
      return l;
    };
    if (s.size() == 1 && d.size() == 1) {
      UnifiedBone k;
      k.type = UnifiedType::Constrained;
      k.source.bone = s[0];
      k.target.bone = d[0];
      k.name = uniqueName(S.bones[s[0]].name, "target:");
      made.push_back(k);
    } else if (s.size() > 1 && d.size() == 1) {  // source chain, target split
      std::vector<double> f = lengthsOf(S, s, src.height);
      double acc = 0;
      for (size_t i = 0; i < s.size(); ++i) {
        UnifiedBone k;
        k.type = UnifiedType::Loose;
        k.source.bone = s[i];
        k.target = {d[0], acc, acc + f[i]};
        acc += f[i];
        k.name = uniqueName(S.bones[s[i]].name, "target:");
        made.push_back(k);
      }
      made.back().target.to = 1;
    } else if (s.size() == 1 && d.size() > 1) {  // target chain, source split
      std::vector<double> f = lengthsOf(D, d, dst.height);
      double acc = 0;
      for (size_t i = 0; i < d.size(); ++i) {
        UnifiedBone k;
        k.type = UnifiedType::Loose;
        k.source = {s[0], acc, acc + f[i]};
        k.target.bone = d[i];
        acc += f[i];
        k.name = uniqueName(D.bones[d[i]].name, "target:");
        made.push_back(k);
      }
      made.back().source.to = 1;
    } else if (s.size() == 1 && d.empty()) {
      UnifiedBone k;
      k.type = UnifiedType::Virtual;
      k.source.bone = s[0];
      k.name = uniqueName(S.bones[s[0]].name, "target:");
      made.push_back(k);
    } else if (s.empty() && d.size() == 1) {
      UnifiedBone k;
      k.type = UnifiedType::Virtual;
      k.target.bone = d[0];
      k.name = uniqueName(D.bones[d[0]].name, "target:");
      made.push_back(k);
    } else {
      throw InputError(file, "pairs[" + std::to_string(pi) + "]", "unsupported pair shape");
    }
    for (size_t i = first; i < made.size(); ++i) groupFirst.push_back(first);
  }

  // --- 2. parents: chains link in order; a group's first bone hangs from the unified
  // bone that ends at its nearest referenced ancestor (source side first).
  // Per bone of each side, the unified bones that reference it: one when it is whole,
  // the pieces in order along it when it is split against a chain.
  std::map<int, std::vector<int>> srcPieces, dstPieces;
  for (size_t i = 0; i < made.size(); ++i) {
    const UnifiedBone& k = made[i];
    if (!k.source.empty()) srcPieces[k.source.bone].push_back(static_cast<int>(i));
    if (!k.target.empty()) dstPieces[k.target.bone].push_back(static_cast<int>(i));
  }
  // The unified bone that a bone's nearest referenced ancestor on one side gives it (of a
  // split ancestor, the piece at its tail), whether that ancestor is whole there (a chain
  // bone or a 1-to-1 pair), and the ancestor itself.
  struct Anchor {
    int unified = -1, bone = -1;
    bool whole = false;
  };
  auto nearest = [](const Skeleton& sk, int bone, const std::map<int, std::vector<int>>& pieces,
                    const std::vector<UnifiedBone>& bones, bool sourceSide) {
    for (int p = sk.bones[bone].parent; p >= 0; p = sk.bones[p].parent) {
      auto it = pieces.find(p);
      if (it == pieces.end()) continue;
      const BoneRef& r =
          sourceSide ? bones[it->second.back()].source : bones[it->second.back()].target;
      return Anchor{it->second.back(), p, it->second.size() == 1 && r.from <= 0 && r.to >= 1};
    }
    return Anchor{};
  };
  std::vector<Anchor> anchorS(made.size()), anchorD(made.size());  // first bones of groups
  for (size_t i = 0; i < made.size(); ++i) {
    UnifiedBone& k = made[i];
    if (groupFirst[i] != static_cast<int>(i)) {
      k.parent = static_cast<int>(i) - 1;
      continue;
    }
    // Source side first, except where the source's ancestor is split against a chain and
    // the target's is whole: only the chain side knows which of its bones a limb hangs
    // from (a llama's Body split against the Quaternius knight's Body, Hips, Abdomen,
    // Torso: the knight's legs hang from Body, not from the Torso piece at its end).
    if (!k.source.empty()) anchorS[i] = nearest(S, k.source.bone, srcPieces, made, true);
    if (!k.target.empty()) anchorD[i] = nearest(D, k.target.bone, dstPieces, made, false);
    const Anchor &fromS = anchorS[i], &fromD = anchorD[i];
    k.parent = k.source.empty() ? fromD.unified : fromS.unified;
    if (fromS.unified >= 0 && !fromS.whole && fromD.unified >= 0 && fromD.whole)
      k.parent = fromD.unified;
    // A pair across the hierarchy (a hoof on an IK bone beside the leg, with a foot below
    // the shin): when the target's anchor holds a source bone below the source's own
    // anchor, the limb is the deeper of the two and the bone hangs from it. (Not where that
    // anchor is a piece of a chain split against one bone: the chain side places its limbs.)
    if (fromS.unified >= 0 && fromD.unified >= 0 && fromD.whole && fromS.unified != fromD.unified) {
      const BoneRef& deeper = made[fromD.unified].source;
      if (!deeper.empty() && S.isAncestor(fromS.bone, deeper.bone)) k.parent = fromD.unified;
    }
  }
  // A virtual bone hanging from a split bone rides with the piece its nearest paired
  // sibling hangs from, not with the tail piece: the horse's Body, split into the
  // mannequin's hips, spine and chest, keeps its void rear-body and tail spokes beside
  // the hind legs on hips (on chest they rode up with it and the hind legs came off at
  // t = 0.3) and its neck spoke beside the forelegs.
  for (size_t i = 0; i < made.size(); ++i) {
    UnifiedBone& k = made[i];
    if (groupFirst[i] != static_cast<int>(i) || k.type != UnifiedType::Virtual) continue;
    const bool sourceSide = !k.source.empty();
    const std::vector<Anchor>& anchors = sourceSide ? anchorS : anchorD;
    if (anchors[i].unified < 0 || anchors[i].whole) continue;
    const Skeleton& sk = sourceSide ? S : D;
    const std::vector<int>& on = (sourceSide ? srcPieces : dstPieces).at(anchors[i].bone);
    const Vec3 head = sk.bones[sourceSide ? k.source.bone : k.target.bone].head;
    double best = std::numeric_limits<double>::infinity();
    for (size_t j = 0; j < made.size(); ++j) {
      const UnifiedBone& m = made[j];
      const BoneRef& r = sourceSide ? m.source : m.target;
      if (j == i || groupFirst[j] != static_cast<int>(j) || m.type == UnifiedType::Virtual ||
          r.empty() || anchors[j].bone != anchors[i].bone ||
          std::find(on.begin(), on.end(), m.parent) == on.end())
        continue;
      const double d = length(sk.bones[r.bone].head - head);
      if (d < best) {
        best = d;
        k.parent = m.parent;
      }
    }
  }

  // A paired bone whose nearest ancestors on the two sides differ, one of them a void bone
  // of the other character that hangs (through void bones of that character) from the
  // first, hangs from that void bone: both hierarchies then hold (the llama's Neck below
  // its void Shoulders, the Quaternius knight's Neck below its Torso through it), where
  // hanging from the Torso piece beside the Shoulders broke the llama's. Its frame comes
  // from the two characters' own bone frames (frameAt), whatever it hangs from.
  auto throughVoids = [&](int from, int to, bool sourceOnly) {
    for (int v = from; v >= 0; v = made[v].parent) {
      if (v == to) return true;
      const UnifiedBone& m = made[v];
      if (m.type != UnifiedType::Virtual || (sourceOnly ? m.source.empty() : m.target.empty()))
        return false;
    }
    return false;
  };
  for (size_t i = 0; i < made.size(); ++i) {
    UnifiedBone& k = made[i];
    if (groupFirst[i] != static_cast<int>(i) || k.source.empty() || k.target.empty()) continue;
    const int s = anchorS[i].unified, d = anchorD[i].unified;
    if (s < 0 || d < 0 || s == d) continue;
    if (k.parent == s && throughVoids(d, s, false))
      k.parent = d;
    else if (k.parent == d && throughVoids(s, d, true))
      k.parent = s;
  }

  // --- 3. order: depth-first from the roots, in pair order
  std::vector<std::vector<int>> kids(made.size());
  std::vector<int> roots;
  for (size_t i = 0; i < made.size(); ++i)
    (made[i].parent < 0 ? roots : kids[made[i].parent]).push_back(static_cast<int>(i));
  std::vector<int> order, newIndex(made.size(), -1);
  std::function<void(int)> visit = [&](int i) {
    newIndex[i] = static_cast<int>(order.size());
    order.push_back(i);
    for (int c : kids[i]) visit(c);
  };
  for (int r : roots) visit(r);
  if (order.size() != made.size())
    throw InputError(file, "pairs", "the pairs do not form a hierarchy (a parent cycle)");

  UnifiedSkeleton U;
  U.t = t;
  for (int i : order) {
    UnifiedBone k = made[i];
    k.parent = k.parent >= 0 ? newIndex[k.parent] : -1;
    U.bones.push_back(k);
  }

  // --- 4. geometry at t
  Vec3 cS = src.bounds.center(), cD = dst.bounds.center();
  Vec3 eS = src.bounds.extents(), eD = dst.bounds.extents();
  auto characterMap = [&](Vec3 p, bool toTarget) {
    Vec3 r;
    for (int a = 0; a < 3; ++a) {
      double es = std::max(eS[a], minExtS), ed = std::max(eD[a], minExtD);
      r[a] = toTarget ? cD[a] + (p[a] - cS[a]) * ed / es : cS[a] + (p[a] - cD[a]) * es / ed;
    }
    return r;
  };
  // Shape is lerped at a common size, then scaled to the unified height H(t) = lerp of the
  // rest heights (the size pose transfer scales root motion by): each side's positions and
  // boxes are taken times H(t) / its own height. Lerping raw world units would let the
  // larger character dominate the shape (a centimetre fox, 79 tall, against a 1.5 m man
  // stays fox-shaped until t ~ 0.98); this way t = 0.5 is halfway in shape, exactly the
  // source at t = 0 and the target at t = 1.
  const double height = src.height + (dst.height - src.height) * t;
  const double toS = src.height > 0 ? height / src.height : 1;
  const double toD = dst.height > 0 ? height / dst.height : 1;
  auto scaled = [](Box b, double f) {
    if (!b.empty()) b.min = b.min * f, b.max = b.max * f;
    return b;
  };
  const double noLength = 1e-9 * std::max(src.height, dst.height);  // a bone without direction
  // The head at t of a bone paired on both sides (a lerp of the two sides' joints).
  auto pairedHead = [&](const UnifiedBone& k) {
    const RefGeometry gs = refGeometry(S, k.source, src.height);
    const RefGeometry gd = refGeometry(D, k.target, dst.height);
    return lerp(gs.head * toS, gd.head * toD, t);
  };
  // Of a virtual bone, the paired bone it leads to on its own side (one standing for a
  // child of its own bone from that child's head, which lies at its tail), or -1. The
  // paired bone may hang elsewhere in the unified skeleton (the neck from the body, where
  // the fox has it).
  auto bridgedChild = [&](size_t i) {
    const UnifiedBone& k = U.bones[i];
    const bool sourceSide = !k.source.empty();
    const Skeleton& sk = sourceSide ? S : D;
    const int ownBone = sourceSide ? k.source.bone : k.target.bone;
    const double ownHeight = sourceSide ? src.height : dst.height;
    constexpr double kJointTolerance = 1e-3;  // of the rest height: the child starts at the tail
    int best = -1;
    double bestDistance = std::numeric_limits<double>::infinity();
    for (size_t j = 0; j < U.bones.size(); ++j) {
      const UnifiedBone& c = U.bones[j];
      if (c.source.empty() || c.target.empty()) continue;
      const BoneRef& r = sourceSide ? c.source : c.target;
      if (r.from > 0 || sk.bones[r.bone].parent != ownBone) continue;
      const double d = length(sk.bones[r.bone].head - sk.bones[ownBone].tail);
      if (d <= kJointTolerance * ownHeight && d < bestDistance)
        bestDistance = d, best = static_cast<int>(j);
    }
    return best;
  };
  for (size_t i = 0; i < U.bones.size(); ++i) {
    UnifiedBone& k = U.bones[i];
    const UnifiedBone* parent = k.parent >= 0 ? &U.bones[k.parent] : nullptr;
    Box ownS, ownD;
    Vec3 hs, ts, hd, td;
    if (!k.source.empty()) {
      RefGeometry g = refGeometry(S, k.source, src.height);
      hs = g.head * toS, ts = g.tail * toS, ownS = scaled(g.ownBox, toS), k.sourceBox = g.boneBox;
    }
    if (!k.target.empty()) {
      RefGeometry g = refGeometry(D, k.target, dst.height);
      hd = g.head * toD, td = g.tail * toD, ownD = scaled(g.ownBox, toD), k.targetBox = g.boneBox;
    }
    Vec3 frameDir;  // the bone's direction, kept even where a virtual bone has shrunk to 0
    if (k.type != UnifiedType::Virtual) {
      k.head = lerp(hs, hd, t);
      k.tail = lerp(ts, td, t);
      k.box = lerpBox(ownS, ownD, t);
      frameDir = k.tail - k.head;
      // A piece of no length (a zero-length bone in a chain, or its share of the single
      // bone it is split against) takes the direction of the bones it stands for, so that
      // at t = 1 (or 0) its frame is that character's bone frame and the delta it carries
      // means the same rotation there; the parent's frame would be another.
      if (length(frameDir) <= noLength)
        frameDir = lerp(S.bones[k.source.bone].frame.col(1), D.bones[k.target.bone].frame.col(1), t);
    } else {
      // The missing side's head and tail: through the anchor's box mapping at t (below), or
      // the whole characters' boxes without any anchor.
      const bool hasSource = !k.source.empty();
      const Vec3 h = hasSource ? hs : hd, tl = hasSource ? ts : td;
      const UnifiedBone* anchor = parent;
      while (anchor && (anchor->source.empty() || anchor->target.empty()))
        anchor = anchor->parent >= 0 ? &U.bones[anchor->parent] : nullptr;
      // (Mapped in the characters' own units, then scaled like everything else.)
      const double own = hasSource ? toS : toD, other = hasSource ? toD : toS;
      const Vec3 h0 = h / own, tl0 = tl / own;
      // A detached root (a quadruped's IK foot beside the body tree) finds no anchor, or
      // one without a part (the floor bone): the nearest pair already placed whose bone
      // on this side has a part carries it instead, so the shrinking foot sinks into its
      // leg rather than into the floor (horse -> mannequin: four specks by the hooves).
      const double ownHeight = hasSource ? src.height : dst.height;
      auto sideBone = [&](const UnifiedBone& u) -> const Bone& {
        return hasSource ? S.bones[u.source.bone] : D.bones[u.target.bone];
      };
      if (!anchor || !hasPartGeometry(sideBone(*anchor), ownHeight)) {
        double best = std::numeric_limits<double>::infinity();
        for (size_t j = 0; j < i; ++j) {
          const UnifiedBone& c = U.bones[j];
          if (c.source.empty() || c.target.empty()) continue;
          const Bone& cb = sideBone(c);
          if (!hasPartGeometry(cb, ownHeight)) continue;
          const Vec3 seg = cb.tail - cb.head;
          const double len2 = dot(seg, seg);
          const double u = len2 > 0 ? std::clamp(dot(h0 - cb.head, seg) / len2, 0.0, 1.0) : 0.0;
          const double dist = length(h0 - (cb.head + seg * u));
          if (dist < best) best = dist, anchor = &c;
        }
      }
      // A virtual bone exists fully on its own side and shrinks to nothing on the other:
      // the box is lerped to a zero box at the bone's head (paper: lerp_box(b, b_0, t)).
      const double along = hasSource ? 1 - t : t;
      Vec3 head, dir;
      if (anchor) {
        // Carried by the anchor's own box mapping at t, the way the blend maps the anchor's
        // part, and drawn toward the anchor's box centre as it shrinks: the virtual subtree
        // is the image of its own side's under a scaling by `along` about that centre, so
        // its parts stay joined to each other and sink into the anchor. A lerp of world
        // positions between the two characters is right only at the ends: where the anchor
        // turns between them (a horse's level Body onto a man's upright hips) the joint
        // leaves the anchor's surface and the shrinking part floats free. Past the anchor's
        // box the joint keeps its offset from the box at common size: extrapolated, the
        // box's stretch magnified it (the horse's tail-base and rear-body spokes, 1.4 above
        // its short Body, rose off the hind legs as the Body stretched toward the
        // mannequin's torso; fox -> horse: 5 solid pieces at t = 0.6-0.9, now 1).
        const Bone& ab = sideBone(*anchor);
        const Box& from = hasSource ? anchor->sourceBox : anchor->targetBox;
        const Vec3 mh = mapThroughBoxes(h0, ab, from, *anchor, anchor->box, own);
        const Vec3 centre = anchor->head + anchor->frame * anchor->box.center();
        head = centre + (mh - centre) * along;
        dir = mapThroughBoxes(tl0, ab, from, *anchor, anchor->box, own) - mh;
      } else {
        const Vec3 mh = characterMap(h0, hasSource) * other, mt = characterMap(tl0, hasSource) * other;
        head = hasSource ? lerp(h, mh, t) : lerp(mh, h, t);
        dir = hasSource ? lerp(tl - h, mt - mh, t) : lerp(mt - mh, tl - h, t);
      }
      const double ownLength = length(tl - h);
      double len = ownLength * along;
      k.head = head;
      k.tail = head + normalize(dir) * len;
      frameDir = dir;
      const Box& ownBox = hasSource ? ownS : ownD;
      k.box.min = ownBox.min * along;
      k.box.max = ownBox.max * along;
      // A bridge: a virtual bone between paired bones (the horse's Shoulders between its
      // Body and the Neck that pairs with the fox's neck) reaches the head of the paired
      // bone it leads to, its part stretched along it and thinned by `along` across, so
      // the pair beyond stays joined to the body. Shrunk whole, it left a gap where the
      // paired neck's head (a lerp of both characters' joints) parts from its tail (fox ->
      // horse with the repairs: 36 solid pieces over 11 steps of t, now 23). On its own side
      // (along 1) it is that character's bone as it is.
      if (const int c = bridgedChild(i); c >= 0 && along < 1 && ownLength > noLength) {
        const Vec3 reach = pairedHead(U.bones[c]) - head;
        const double span = length(reach);
        if (span > noLength) {
          k.tail = head + reach;
          frameDir = reach;
          k.box.min.y = ownBox.min.y * span / ownLength;
          k.box.max.y = ownBox.max.y * span / ownLength;
        }
      }
    }
    k.length = length(k.tail - k.head);
    k.frame = frameAt(k, frameDir, S, D, t, parent ? parent->frame : Mat3{}, noLength);
  }
  return U;
}

}  // namespace charmix
