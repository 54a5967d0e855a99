#include "correspond/bone_costs.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <utility>

#include "correspond/body_plan.h"

namespace charmix {

namespace {

/// Limbs this close to the midline (rest heights, spine frame X) are on neither side.
constexpr double kMidline = 0.03;

}  // namespace

int sideOfZone(double x) {
  return x > kMidline ? 1 : x < -kMidline ? -1 : 0;
}

int sideOfMidline(const CorrSkeleton& c, int i) {
  return sideOfZone(c.nodes[i].headInSpineFrame.x);
}

bool isSpoke(const CorrSkeleton& c, int i) {
  return i < c.bones && c.bodyRoot >= 0 && i != c.bodyRoot && c.inSubtree(i, c.bodyRoot) &&
         sideOfMidline(c, i) == 0;
}

bool isLimbTop(const CorrSkeleton& c, int i) {
  return i < c.bones && c.bodyRoot >= 0 && i != c.bodyRoot && c.inSubtree(i, c.bodyRoot) &&
         c.hangsFromFork(i) && sideOfMidline(c, i) != 0;
}

bool opposedSpokes(const CorrSkeleton& S, int s, const CorrSkeleton& D, int d) {
  return isSpoke(S, s) && isSpoke(D, d) &&
         dot(S.nodes[s].worldDirection, D.nodes[d].worldDirection) < 0;
}

CorrSkeleton normaliseSkeleton(const Skeleton& sk, double height,
                               const NormaliseSettings& ns) {
  CorrSkeleton c;
  c.bones = sk.size();
  c.nodes.resize(c.bones + 1);
  std::vector<int> roots = sk.roots();
  // Subtree sizes pick the reference root: the body tree, not an IK helper beside it.
  std::vector<int> subtree(c.bones, 1);
  for (int i = c.bones - 1; i >= 0; --i)
    if (sk.bones[i].parent >= 0) subtree[sk.bones[i].parent] += subtree[i];
  int ref = -1;
  for (int r : roots)
    if (ref < 0 || subtree[r] > subtree[ref]) ref = r;

  // Bones without geometry above the body (a floor "master" bone, an armature joint)
  // would put the centre on the floor for one rig and at the hips for another.
  std::vector<int> geometry(c.bones, 0);  // part vertices in the subtree
  for (int i = c.bones - 1; i >= 0; --i) {
    geometry[i] += sk.bones[i].partVertices;
    if (sk.bones[i].parent >= 0) geometry[sk.bones[i].parent] += geometry[i];
  }
  if (ns.skipHelperRoots && ref >= 0 && geometry[ref] > 0) {
    while (sk.bones[ref].partVertices == 0 && !sk.bones[ref].children.empty()) {
      int next = -1;
      for (int ch : sk.bones[ref].children)
        if (next < 0 || subtree[ch] > subtree[next]) next = ch;
      // A part-less bone whose geometry splits between children (one holding the hips and
      // both legs beside them) is where the body branches: descending to the largest child
      // would leave the legs outside the body tree, as satellites.
      if (geometry[next] == 0 || geometry[next] < ns.bodyShare * geometry[ref]) break;
      ref = next;
    }
  }
  std::vector<int> level(c.bones, 0);
  for (int i = 0; i < c.bones; ++i) {
    int p = sk.bones[i].parent;
    if (p < 0) continue;
    level[i] = level[p] + (ns.levelCountsForks ? (sk.bones[p].children.size() >= 2 ? 1 : 0) : 1);
  }
  c.bodyRoot = ref;
  const int levelOrigin = ns.levelsFromBodyRoot && ref >= 0 ? level[ref] : 0;
  if (height <= 0 || ns.scaleByLargestExtent) {
    Box b;
    for (const Bone& bone : sk.bones) {
      b.extend(bone.head);
      b.extend(bone.tail);
    }
    height = b.empty() ? 1 : std::max({b.extents().x, b.extents().y, b.extents().z});
    if (height <= 0) height = 1;
  }
  c.height = height;
  Vec3 origin = ref >= 0 ? sk.bones[ref].head : Vec3{};
  const Mat3 rootFrame = ref >= 0 ? sk.bones[ref].frame : Mat3{};
  for (int i = 0; i < c.bones; ++i) {
    const Bone& b = sk.bones[i];
    CorrSkeleton::Node& n = c.nodes[i];
    n.parent = b.parent >= 0 ? b.parent : c.bones;
    n.children = b.children;
    n.level = level[i] - levelOrigin;
    n.head = (b.head - origin) / height;
    n.headInRootFrame = transpose(rootFrame) * n.head;
    n.length = b.length / height;
    Vec3 dir = normalize(b.tail - b.head);
    Mat3 parentFrame = b.parent >= 0 ? sk.bones[b.parent].frame : Mat3{};
    n.direction = transpose(parentFrame) * dir;
    n.worldDirection = dir;
    n.subtreeVertices = geometry[i];
  }
  // The spine frame: X stays left-right; Y runs along the body.
  Vec3 top{0, 1, 0};
  double best = -1;
  for (int i = 0; i < c.bones; ++i)
    if (c.nodes[i].head.y > best) {
      best = c.nodes[i].head.y;
      top = c.nodes[i].head;
    }
  Vec3 up = normalize(Vec3{0, top.y, top.z});
  if (up.y <= 0) up = {0, 1, 0};
  if (ns.bodyAxisFromStance) {
    // Feet planted front and back make the body horizontal; a biped's feet stand side
    // by side. Heads and tails near the floor, in height units.
    double floor = 1e300;
    for (const Bone& b : sk.bones) floor = std::min({floor, b.head.y, b.tail.y});
    double zmin = 1e300, zmax = -1e300;
    for (const Bone& b : sk.bones)
      for (Vec3 p : {b.head, b.tail})
        if ((p.y - floor) / height < 0.05) {
          zmin = std::min(zmin, p.z / height);
          zmax = std::max(zmax, p.z / height);
        }
    const bool horizontal = zmax - zmin > 0.35;
    up = horizontal ? Vec3{0, 0, top.z >= 0 ? 1.0 : -1.0} : Vec3{0, 1, 0};
  }
  const Vec3 forward{0, -up.z, up.y};  // X × up: right-handed with X and up
  for (int i = 0; i < c.bones; ++i) {
    Vec3 h = c.nodes[i].head;
    c.nodes[i].headInSpineFrame = {h.x, dot(h, up), dot(h, forward)};
    Vec3 t = (sk.bones[i].tail - origin) / height;
    c.nodes[i].tailInSpineFrame = {t.x, dot(t, up), dot(t, forward)};
    if (up.z < 0) {  // a quadruped facing -Z: turned about Y to face +Z like the others
      const Vec3 w = c.nodes[i].worldDirection;
      c.nodes[i].worldDirection = {-w.x, w.y, -w.z};
    }
  }
  {
    Box box;
    for (int i = 0; i < c.bones; ++i) box.extend(c.nodes[i].headInSpineFrame);
    if (!box.empty()) c.spineExtent = box.extents();
  }
  {
    Box box;
    for (const Bone& b : sk.bones) {
      box.extend(b.head / height);
      box.extend(b.tail / height);
    }
    if (!box.empty()) c.extent = box.extents();
  }
  if (ref >= 0) {
    // Arc position: bones are stored parents first, so one pass down gives the length
    // above each head and one pass up the longest length below it.
    std::vector<double> above(c.bones, 0), below(c.bones, 0);
    std::vector<char> under(c.bones, 0);
    under[ref] = 1;
    for (int i = 0; i < c.bones; ++i) {
      int p = sk.bones[i].parent;
      if (i != ref && p >= 0 && under[p]) {
        under[i] = 1;
        above[i] = above[p] + c.nodes[p].length;
      }
    }
    for (int i = c.bones - 1; i >= 0; --i) {
      below[i] += c.nodes[i].length;
      int p = sk.bones[i].parent;
      if (p >= 0) below[p] = std::max(below[p], below[i]);
    }
    for (int i = 0; i < c.bones; ++i) {
      if (!under[i]) continue;
      double total = above[i] + below[i];
      c.nodes[i].arc = total > 0 ? (above[i] + 0.5 * c.nodes[i].length) / total : 0;
    }
  }
  {
    double total = 0;
    std::vector<double> volume(c.bones, 0);
    for (int i = 0; i < c.bones; ++i) {
      const Box& b = sk.bones[i].part;
      if (b.empty()) continue;
      Vec3 e = b.extents();
      volume[i] = e.x * e.y * e.z;
      total += volume[i];
    }
    for (int i = 0; i < c.bones; ++i) c.nodes[i].volumeShare = total > 0 ? volume[i] / total : 0;
  }
  CorrSkeleton::Node& v = c.nodes[c.bones];
  v.parent = -1;
  v.children = roots;
  v.level = -1 - levelOrigin;
  // Euler tour over the virtual tree for constant-time subtree tests.
  c.enter.assign(c.bones + 1, 0);
  c.leave.assign(c.bones + 1, 0);
  int clock = 0;
  std::function<void(int)> visit = [&](int i) {
    c.enter[i] = clock++;
    for (int ch : c.nodes[i].children) visit(ch);
    c.leave[i] = clock;
  };
  visit(c.bones);
  if (ref >= 0) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int i = 0; i < c.bones; ++i) {
      if (!isLimbTop(c, i)) continue;
      lo = std::min(lo, c.nodes[i].headInSpineFrame.y);
      hi = std::max(hi, c.nodes[i].headInSpineFrame.y);
    }
    if (lo <= hi) c.limbCentre = 0.5 * (lo + hi);
  }
  return c;
}

BoneCosts::BoneCosts(const CorrSkeleton& source, const CorrSkeleton& target,
                     const CostSettings& s, CostOverride override,
                     const BodyPartAgreement* parts)
    : src_(source), dst_(target), s_(s), override_(std::move(override)), parts_(parts) {
  const double ns = source.bones, nd = target.bones;
  double alpha = s.c1 * std::min(ns, nd) + s.c2 * std::abs(ns - nd) + s.c3;  // supp. §1.3
  switch (s.voidRule) {
    case VoidRule::Paper: voidFactor_ = alpha; break;
    case VoidRule::Rounded: voidFactor_ = std::round(alpha); break;
    case VoidRule::Authors:
      if (ns >= 30 && nd >= 30) alpha = 5;
      voidFactor_ = 1 + std::round(alpha);
      break;
  }
}

double BoneCosts::octantTerm(Vec3 a, Vec3 b, double lateralWeight) const {
  auto sign = [&](double x, double zone) { return x > zone ? 1 : (x < -zone ? -1 : 0); };
  int mismatches = 0;
  double soft = 0, lateral = 0;
  using F = CostSettings::OctantFrame;
  const bool perAxis = s_.deadZonePerAxis && s_.octantFrame != F::RootBone;
  const Vec3 ea = s_.octantFrame == F::Spine ? src_.spineExtent : src_.extent;
  const Vec3 eb = s_.octantFrame == F::Spine ? dst_.spineExtent : dst_.extent;
  for (int k = 0; k < 3; ++k) {
    double za = s_.octantDeadZone * (perAxis ? ea[k] : 1.0);
    double zb = s_.octantDeadZone * (perAxis ? eb[k] : 1.0);
    if (k == 0 && s_.lateralDeadZone >= 0) za = zb = s_.lateralDeadZone;  // X: left-right
    if (s_.octantRule == OctantRule::SoftMismatches) {
      auto ramp = [](double x, double zone) {
        return zone > 0 ? std::clamp(x / zone, -1.0, 1.0) : (x > 0 ? 1.0 : x < 0 ? -1.0 : 0.0);
      };
      soft += 0.5 * std::abs(ramp(a[k], za) - ramp(b[k], zb));
      continue;
    }
    int sa = sign(a[k], za), sb = sign(b[k], zb);
    if (s_.octantRule == OctantRule::TernaryMismatches) {
      mismatches += sa != sb;
      if (k == 0 && sa != sb) lateral += lateralWeight - 1;
    } else if (sa != 0 && sb != 0 && sa != sb) {
      ++mismatches;  // in the dead zone a coordinate is on neither side: no disagreement
    }
  }
  if (s_.octantRule == OctantRule::SoftMismatches) return soft;
  if (s_.octantRule == OctantRule::DifferentOctant) return mismatches > 0 ? 1 : 0;
  return mismatches + lateral;
}

double BoneCosts::partsApart(int s, int d) const {
  if (!parts_ || s_.bodyPartWeight <= 0 || s >= src_.bones || d >= dst_.bones) return 0;
  return s_.bodyPartWeight * parts_->apart(s, d);
}

double BoneCosts::partLost(int node, bool fromSource) const {
  if (!parts_ || s_.bodyPartWeight <= 0 || node >= (fromSource ? src_ : dst_).bones) return 0;
  return s_.bodyPartWeight * (fromSource ? parts_->sourceKeep : parts_->targetKeep)[node];
}

double BoneCosts::leafToLeaf(int s, int d) const { return eqOne(s, d, ~0u) + partsApart(s, d); }

double BoneCosts::branchToBranch(int s, int d) const {
  const unsigned terms = s_.branchEqOneTerms;
  if (s_.branchDirectionWeight == 1 || !(terms & kDirectionTerm) || override_.pair)
    return eqOne(s, d, terms) + partsApart(s, d);
  return eqOne(s, d, terms & ~kDirectionTerm) +
         s_.branchDirectionWeight * eqOne(s, d, kDirectionTerm) + partsApart(s, d);
}

double BoneCosts::eqOne(int s, int d, unsigned terms) const {
  if (override_.pair) return override_.pair(s, d);
  const CorrSkeleton::Node& a = src_.nodes[s];
  const CorrSkeleton::Node& b = dst_.nodes[d];
  double c = 0;  // supplement Eq. 1
  if (s_.length && (terms & kLengthTerm)) c += s_.lengthWeight * std::abs(a.length - b.length);
  if (s_.position && (terms & kPositionTerm))
    c += s_.positionWeight * length(a.head - b.head);
  if (s_.level && s_.levelRule == CostSettings::LevelRule::Absolute && (terms & kLevelTerm))
    c += s_.levelWeight * std::abs(a.level - b.level);
  // A limb's first bone (hanging from a fork) decides its side; the bones below follow
  // it, so a user's forced left-to-right swap carries its chain along.
  const bool limbTop = src_.hangsFromFork(s) || dst_.hangsFromFork(d);
  if (s_.octant && (terms & kOctantTerm)) {
    using F = CostSettings::OctantFrame;
    const double lw = limbTop ? s_.lateralWeight : 1;
    Vec3 sa = a.headInSpineFrame, sb = b.headInSpineFrame;
    if (limbTop && s_.limbTopsFromLimbCentre && sideOfMidline(src_, s) != 0 &&
        sideOfMidline(dst_, d) != 0) {
      sa.y -= src_.limbCentre;
      sb.y -= dst_.limbCentre;
    }
    double o = s_.octantFrame == F::RootBone ? octantTerm(a.headInRootFrame, b.headInRootFrame, lw)
               : s_.octantFrame == F::Spine  ? octantTerm(sa, sb, lw)
                                             : octantTerm(a.head, b.head, lw);
    c += s_.octantWeight * o;
  }
  if (s_.arcWeight > 0) c += s_.arcWeight * std::abs(a.arc - b.arc);
  const bool limbRoot = s_.directionSkipsLimbRoots && limbTop;
  if (limbTop && s_.midlineSpokeDirectionWeight > 0 && (terms & kDirectionTerm) &&
      isSpoke(src_, s) && isSpoke(dst_, d) && length(a.worldDirection) > 0 &&
      length(b.worldDirection) > 0)
    c += s_.midlineSpokeDirectionWeight * (1 - dot(a.worldDirection, b.worldDirection));
  if (s_.parentDirection && (terms & kDirectionTerm) && !limbRoot) {
    double la = length(a.direction), lb = length(b.direction);
    if (la > 0 && lb > 0) c += 1 - dot(a.direction, b.direction) / (la * lb);
  }
  return c;
}

double BoneCosts::lengthToVoid(int node, bool fromSource) const {
  const CorrSkeleton& sk = fromSource ? src_ : dst_;
  return voidFactor_ * sk.nodes[node].length;
}

double BoneCosts::skipToVoid(int node, bool fromSource) const {
  if (override_.lose) return leafToVoid(node, fromSource);
  // A skipped chain bone (one child) mostly ends in a one-to-many pair (Algorithm 1 and
  // the run absorption); a skipped fork may well go to void.
  const bool chain = (fromSource ? src_ : dst_).nodes[node].children.size() == 1;
  const double share = !s_.skipPaysGeometry ? 0 : chain ? s_.skipGeometryFactor : 1;
  return lengthToVoid(node, fromSource) + share * geometryToVoid(node, fromSource) +
         share * partLost(node, fromSource);
}

double BoneCosts::geometryToVoid(int node, bool fromSource) const {
  const CorrSkeleton::Node& n = (fromSource ? src_ : dst_).nodes[node];
  return s_.voidGeometryWeight * n.volumeShare;
}

double BoneCosts::leafToVoid(int node, bool fromSource) const {
  if (override_.lose) return override_.lose(node, fromSource);
  return lengthToVoid(node, fromSource) + geometryToVoid(node, fromSource) +
         partLost(node, fromSource);
}

double BoneCosts::branchTerm(int s, int d) const {
  if (!s_.branchTerm || override_.pair) return 0;
  // w: from the bone's head to the root's head (supplement Eq. 2); heads are already
  // relative to the root head, so w = −head.
  Vec3 ws = -src_.nodes[s].head, wd = -dst_.nodes[d].head;
  double ls = length(ws), ld = length(wd);
  double cosine = ls > 1e-9 && ld > 1e-9 ? dot(ws, wd) / (ls * ld) : 0;
  switch (s_.branchSign) {
    case BranchSign::PlusCosine: return cosine;
    case BranchSign::MinusCosine: return -cosine;
    case BranchSign::CosineDistance: return 1 - cosine;
  }
  return 0;
}

}  // namespace charmix
