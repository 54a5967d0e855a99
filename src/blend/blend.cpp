#include "blend/blend.h"

#include "blend/deformed_parts.h"
#include "blend/part_colours.h"
#include "blend/specks.h"

#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <exception>
#include <optional>

#include "core/errors.h"
#include "core/voxel_budget.h"
#include "core/palette.h"
#include "core/texture.h"
#include "core/pose.h"
#include "io/file_bytes.h"
#include "io/ply.h"
#include "io/pose_json.h"
#include "io/rig_json.h"
#include "io/unified_json.h"
#include "io/vdb_parts.h"
#include "io/vdb_surface.h"
#include "core/unified_skeleton.h"
#include "unify/unify.h"

namespace charmix {
namespace {

constexpr int kHalfWidth = 3;  // voxels of narrow band written
constexpr int kCoarse = 4;     // coarse-to-fine factor
// How far past its box (in box diagonals) a part's solid may widen its culling box, where
// the mapping does not magnify it. Bounding-box mapping extrapolates affinely beyond the
// box, magnifying by the ratio of the unified box to the part's: a solid that reaches far
// past a small box (the cow's Tail3, long triangles on 16 vertices) magnified so turned
// into a dozen spurious pieces at in-between t of horse -> cow.
constexpr double kSolidReach = 0.5;

/// Bounding-box mapping (§7.1) from one box onto another, per axis: centre onto centre,
/// extents scaled (an axis without extent maps onto the target's centre).
struct BoxMap {
  Vec3 fromCentre, toCentre, scale;
  BoxMap() = default;
  BoxMap(const Box& from, const Box& to) : fromCentre(from.center()), toCentre(to.center()) {
    const Vec3 ef = from.extents(), et = to.extents();
    for (int a = 0; a < 3; ++a) scale[a] = ef[a] > 0 ? et[a] / ef[a] : 0;
  }
  Vec3 operator()(Vec3 p) const {
    Vec3 r;
    for (int a = 0; a < 3; ++a) r[a] = toCentre[a] + (p[a] - fromCentre[a]) * scale[a];
    return r;
  }
};

/// One unified bone, ready to evaluate.
struct BoneField {
  Mat4 worldToBone;  // posed
  double stretch = 1;  // largest factor by which worldToBone lengthens a vector
  Box box;           // lerped, bone-local
  Box padded;        // box grown by the band, for culling
  int srcPart = -1, dstPart = -1;
  Box srcBox, dstBox;
  BoxMap toSrc, toDst;  // box -> srcBox, box -> dstBox (per sample: set once here)
  double weightDst = 0;  // lerp weight of the target side; 0 or 1 for one-sided bones
  double srcScale = 1, dstScale = 1;  // unified-box size / part-box size (diagonals)
};

Vec3 mapBox(Vec3 p, const Box& from, const Box& to) { return BoxMap(from, to)(p); }

/// Polynomial smooth minimum of radius k (k = 0: min): equal to min where |a - b| >= k,
/// below both by at most k/4 where they meet.
double smoothMin(double a, double b, double k) {
  if (k <= 0) return std::min(a, b);
  const double g = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - g * g * k * 0.25;
}

struct Evaluator {
  const PartFieldSet& src;
  const PartFieldSet& dst;
  std::vector<BoneField> bones;
  double far = 1e30;
  const DeformedCharacter* srcAdvect = nullptr;  // mode advect: query points move instead
  const DeformedCharacter* dstAdvect = nullptr;
  double smooth = 0;  // smooth-union radius, world units

  /// Bone k's field at x; where it is above `bound`, any value above `bound` (the sides
  /// are then not sampled: a cheap lower bound of each says it is that far).
  double bone(size_t k, Vec3 x, double bound = 1e300) const {
    const BoneField& b = bones[k];
    Vec3 p = transformPoint(b.worldToBone, x);
    if (p.x < b.padded.min.x || p.y < b.padded.min.y || p.z < b.padded.min.z ||
        p.x > b.padded.max.x || p.y > b.padded.max.y || p.z > b.padded.max.z)
      return far;
    // Each side's distance is measured in its own character's units; scale it into the
    // unified bone's by the box ratio before lerping, or a centimetre fox outweighs a
    // metre man whatever t says (and two spheres lerp to a true distance, not just the
    // right zero set).
    Vec3 qs, qd;
    double ls = 0, ld = 0;
    if (b.weightDst < 1) {
      qs = b.toSrc(p);
      if (srcAdvect) qs = srcAdvect->advect(b.srcPart, qs);
      ls = b.srcScale * src.lowerBoundLocal(b.srcPart, qs);
    }
    if (b.weightDst > 0) {
      qd = b.toDst(p);
      if (dstAdvect) qd = dstAdvect->advect(b.dstPart, qd);
      ld = b.dstScale * dst.lowerBoundLocal(b.dstPart, qd);
    }
    const double low = ls + (ld - ls) * b.weightDst;  // weights >= 0: a lower bound
    if (low > bound) return low;
    double vs = 0, vd = 0;
    if (b.weightDst < 1) vs = b.srcScale * src.sampleLocal(b.srcPart, qs);
    if (b.weightDst > 0) vd = b.dstScale * dst.sampleLocal(b.dstPart, qd);
    return vs + (vd - vs) * b.weightDst;
  }
  /// Bone k's base colour at x: each side's at its box-mapped point (moved as for the
  /// distance), lerped with the distance's weight.
  Vec3 colour(size_t k, Vec3 x, const PartColours& srcColours, const PartColours& dstColours) const {
    const BoneField& b = bones[k];
    const Vec3 p = transformPoint(b.worldToBone, x);
    Vec3 cs, cd;
    if (b.weightDst < 1) {
      Vec3 qs = b.toSrc(p);
      if (srcAdvect) qs = srcAdvect->advect(b.srcPart, qs);
      cs = srcColours.at(b.srcPart, qs);
    }
    if (b.weightDst > 0) {
      Vec3 qd = b.toDst(p);
      if (dstAdvect) qd = dstAdvect->advect(b.dstPart, qd);
      cd = dstColours.at(b.dstPart, qd);
    }
    return cs + (cd - cs) * b.weightDst;
  }
  /// The bones whose culling box reaches the ball of radius `r` about world point `c`:
  /// only they can give a finite value anywhere in it.
  void bonesNear(Vec3 c, double r, std::vector<int>& out) const {
    out.clear();
    for (size_t k = 0; k < bones.size(); ++k) {
      const BoneField& b = bones[k];
      const Vec3 p = transformPoint(b.worldToBone, c);
      const double rr = r * b.stretch;
      if (p.x < b.padded.min.x - rr || p.y < b.padded.min.y - rr || p.z < b.padded.min.z - rr ||
          p.x > b.padded.max.x + rr || p.y > b.padded.max.y + rr || p.z > b.padded.max.z + rr)
        continue;
      out.push_back(static_cast<int>(k));
    }
  }
  double value(Vec3 x, int* arg = nullptr) const { return value(x, nullptr, bones.size(), arg); }
  /// The union over the listed bones (`list` null: bones 0..n-1). Exact where it is below
  /// `limit` (above, some value above it, and `arg` need not be the minimum's): bones
  /// that cannot undercut what the union has so far, or the limit, are not sampled.
  double value(Vec3 x, const int* list, size_t n, int* arg = nullptr, double limit = 1e300) const {
    // The smooth union blends the two nearest parts only: iterating a two-argument smooth
    // min over every bone would deepen by k/4 per overlapping part. A bone at least k above
    // the limit cannot be one of two that blend below it.
    double v = far, second = far;
    const double cut = limit + smooth;
    for (size_t q = 0; q < n; ++q) {
      const size_t k = list ? size_t(list[q]) : q;
      double u = bone(k, x, std::min(smooth > 0 ? second : v, cut));
      if (u < v) {
        second = v;
        v = u;
        if (arg) *arg = static_cast<int>(k);
      } else if (u < second) {
        second = u;
      }
    }
    return smooth > 0 && second < far ? smoothMin(v, second, smooth) : v;
  }
};

/// Runs the two sides' work at once; an error of either is rethrown once both are done
/// (the source's first). Letting it escape parallel_invoke would cancel the other side's
/// task group mid-way, and with it the parallel loops OpenVDB runs while reading a grid,
/// which then leave half-built trees behind (LeakSanitizer: 270 KB nodes per grid).
template <class F, class G>
void bothSides(const F& source, const G& target) {
  std::exception_ptr a, b;
  tbb::parallel_invoke(
      [&] {
        try {
          source();
        } catch (...) {
          a = std::current_exception();
        }
      },
      [&] {
        try {
          target();
        } catch (...) {
          b = std::current_exception();
        }
      });
  if (a) std::rethrow_exception(a);
  if (b) std::rethrow_exception(b);
}

std::string besideRig(const std::string& rig) {
  return (std::filesystem::path(rig).parent_path() / "parts.vdb").string();
}

}  // namespace

struct BlendField::Impl {
  PoseFile pose;
  UnifiedFile uf;
  PartFieldSet src, dst;
  std::unique_ptr<DeformedCharacter> srcDeformed, dstDeformed;  // mode advect
  std::vector<Box> srcDeformedBox, dstDeformedBox;  // per part, bone-local (not rigid)
  Evaluator ev;
  std::vector<int> evBone;
  double t = 0, h = 0;
  Impl(PoseFile p, UnifiedFile u, PartFieldSet s, PartFieldSet d)
      : pose(std::move(p)), uf(std::move(u)), src(std::move(s)), dst(std::move(d)), ev{src, dst, {}, 1e30} {}
};

BlendField::~BlendField() = default;
double BlendField::t() const { return impl_->t; }
double BlendField::voxelSize() const { return impl_->h; }
double BlendField::value(Vec3 x, int* bone) const {
  int arg = -1;
  double v = impl_->ev.value(x, &arg);
  if (bone) *bone = arg >= 0 ? impl_->evBone[arg] : -1;
  return v;
}

BlendField::Mapped BlendField::mapped(Vec3 x) const {
  Mapped m;
  int arg = -1;
  impl_->ev.value(x, &arg);
  if (arg < 0) return m;
  const BoneField& b = impl_->ev.bones[size_t(arg)];
  m.bone = impl_->evBone[size_t(arg)];
  const Vec3 p = transformPoint(b.worldToBone, x);
  m.weightTarget = b.weightDst;
  if (b.srcPart >= 0) m.sourceBone = impl_->src.parts()[size_t(b.srcPart)].bone, m.source = b.toSrc(p);
  if (b.dstPart >= 0) m.targetBone = impl_->dst.parts()[size_t(b.dstPart)].bone, m.target = b.toDst(p);
  return m;
}

BlendField::BlendField(const BlendSettings& s) {
  if (s.mode != "rigid" && s.mode != "revoxelize" && s.mode != "advect")
    throw ConfigError("--mode: expected rigid, revoxelize or advect");
  if (!(s.smoothUnion >= 0)) throw ConfigError("--smooth-union: must be 0 or more voxels");
  if (s.t > 1) throw ConfigError("--t: outside [0, 1]");
  PoseFile pose = readPoseJson(s.posePath);
  UnifiedFile uf = readUnifiedJson(pose.unified);
  const double t = s.t >= 0 ? s.t : uf.skeleton.t;
  if (t != uf.skeleton.t) {  // same rig and pose, geometry at another step
    UnifySettings us;
    us.correspondencePath = uf.correspondence;
    us.sourceRig = uf.sourceRig;
    us.targetRig = uf.targetRig;
    us.t = t;
    uf.skeleton = makeUnified(us).skeleton;
  }
  const UnifiedSkeleton& U = uf.skeleton;
  if (pose.unifiedSide.bones.size() != U.bones.size())
    throw InputError(s.posePath, "unified_bones", "does not match " + pose.unified);
  for (size_t i = 0; i < U.bones.size(); ++i)
    if (pose.unifiedSide.bones[i] != U.bones[i].name)
      throw InputError(s.posePath, "unified_bones[" + std::to_string(i) + "]", "names a different bone");

  // The two sides are independent up to the union: read (and below, deform) them at once.
  std::optional<PartFieldSet> srcRead, dstRead;
  const std::string srcPath = s.sourceParts.empty() ? besideRig(uf.sourceRig) : s.sourceParts;
  const std::string dstPath = s.targetParts.empty() ? besideRig(uf.targetRig) : s.targetParts;
  bothSides([&] { srcRead.emplace(PartFieldSet::read(srcPath)); },
            [&] { dstRead.emplace(PartFieldSet::read(dstPath)); });
  PartFieldSet srcParts = std::move(*srcRead), dstParts = std::move(*dstRead);
  const RigFile srcRig = readRigJson(uf.sourceRig), dstRig = readRigJson(uf.targetRig);
  // Parts voxelized from another character (or an older version of this one) would be
  // mapped through bones they do not belong to: refused, whatever their bone names.
  auto sameCharacter = [](const PartFieldSet& parts, const std::string& partsPath, const RigFile& rig,
                          const std::string& rigPath) {
    if (parts.info().sourceSha256 != rig.source.sha256)
      throw InputError(partsPath, "source_sha256",
                       "holds the parts of '" + parts.info().rigName + "', not of '" + rig.name +
                           "' (" + rigPath + "): voxelize that rig again");
  };
  sameCharacter(srcParts, srcPath, srcRig, uf.sourceRig);
  sameCharacter(dstParts, dstPath, dstRig, uf.targetRig);
  // Boxes grow by the band plus a coarse cell's diagonal, so that every corner of a
  // coarse cell the surface crosses still sees a finite value.
  const double padVoxels = kHalfWidth + 1 + kCoarse * std::sqrt(3.0);
  auto boxes = [](const DeformedCharacter& d, size_t parts) {
    std::vector<Box> out;
    for (size_t i = 0; i < parts; ++i) out.push_back(d.deformedBox(static_cast<int>(i)));
    return out;
  };
  if (s.mode == "revoxelize") {
    // Each side's parts voxelized again from its skinned mesh, in place of the rest parts.
    std::optional<PartFieldSet> a, b;
    std::vector<Box> sb, db;
    // A side whose weight is 0 at this t (the target at t = 0, the source at 1) is never
    // sampled: its rest parts stand in, unvoxelized.
    bothSides(
        [&] {
          DeformedCharacter ds(uf.sourceRig, pose.source.world, srcParts, padVoxels);
          sb = boxes(ds, srcParts.parts().size());
          if (t < 1) a.emplace(ds.revoxelize());
        },
        [&] {
          DeformedCharacter dd(uf.targetRig, pose.target.world, dstParts, padVoxels);
          db = boxes(dd, dstParts.parts().size());
          if (t > 0) b.emplace(dd.revoxelize());
        });
    if (!a) a.emplace(std::move(srcParts));
    if (!b) b.emplace(std::move(dstParts));
    impl_ = std::make_unique<Impl>(std::move(pose), std::move(uf), std::move(*a), std::move(*b));
    impl_->srcDeformedBox = std::move(sb);
    impl_->dstDeformedBox = std::move(db);
  } else {
    impl_ = std::make_unique<Impl>(std::move(pose), std::move(uf), std::move(srcParts),
                                   std::move(dstParts));
  }
  const UnifiedFile& ufr = impl_->uf;
  const PartFieldSet& src = impl_->src;
  const PartFieldSet& dst = impl_->dst;
  impl_->t = t;
  const double h = s.voxelSize > 0 ? s.voxelSize
                                   : src.info().voxelSize + (dst.info().voxelSize - src.info().voxelSize) * t;
  impl_->h = h;

  const UnifiedSkeleton& UU = ufr.skeleton;
  // Unify scales each side by H(t) / its rest height (the common-size lerp).
  const double heightS = srcRig.height, heightD = dstRig.height;
  const double heightT = heightS + (heightD - heightS) * t;
  // The pose's deltas carry translations sized for the unified skeleton it was made on
  // (a shot poses once, at the skeleton's t, and blends every frame at its own t): resized
  // to this t, so that at t = 0 a root's move is the source's own, not a lerp of sizes.
  const double heightPose = heightS + (heightD - heightS) * impl_->pose.t;
  std::vector<Mat4> deltas = impl_->pose.unifiedSide.deltas;
  if (heightPose > 0)
    for (Mat4& d : deltas) d = scaledTranslation(d, heightT / heightPose);
  std::vector<Mat4> posed = posedTransforms(asSkeleton(UU), deltas);
  Evaluator& ev = impl_->ev;
  ev.smooth = s.smoothUnion * h;
  std::vector<int>& evBone = impl_->evBone;  // evaluator bone -> unified bone
  const double pad = padVoxels * h;
  // Deformed patches reach beyond their rest boxes near joints: the culling boxes take
  // them in (mapped into the unified bone's box like any sample point).
  if (s.mode == "advect") {
    bothSides(
        [&] {
          impl_->srcDeformed = std::make_unique<DeformedCharacter>(ufr.sourceRig, impl_->pose.source.world, src, padVoxels);
          impl_->srcDeformed->prepareAdvection();
        },
        [&] {
          impl_->dstDeformed = std::make_unique<DeformedCharacter>(ufr.targetRig, impl_->pose.target.world, dst, padVoxels);
          impl_->dstDeformed->prepareAdvection();
        });
    ev.srcAdvect = impl_->srcDeformed.get();
    ev.dstAdvect = impl_->dstDeformed.get();
    impl_->srcDeformedBox = boxes(*ev.srcAdvect, src.parts().size());
    impl_->dstDeformedBox = boxes(*ev.dstAdvect, dst.parts().size());
  }
  const double toSource = heightS > 0 ? heightT / heightS : 1, toTarget = heightD > 0 ? heightT / heightD : 1;
  for (size_t k = 0; k < UU.bones.size(); ++k) {
    const UnifiedBone& ub = UU.bones[k];
    BoneField b;
    b.srcPart = ub.source.empty() ? -1 : src.find(ufr.sourceBones[ub.source.bone]);
    b.dstPart = ub.target.empty() ? -1 : dst.find(ufr.targetBones[ub.target.bone]);
    // A sliver stands for a part-less bone: the single bone's part belongs to the pieces
    // with a share (stretched over the sliver's long partner it left thin shells).
    if (ub.source.sliver()) b.srcPart = -1;
    if (ub.target.sliver()) b.dstPart = -1;
    if (b.srcPart < 0 && b.dstPart < 0) continue;  // no geometry on either side
    Vec3 e = ub.box.extents();
    if (ub.box.empty() || e.x <= 0 || e.y <= 0 || e.z <= 0) continue;  // shrunk away
    b.worldToBone = inverseAffine(posed[k]);
    {
      // Orthogonal columns (a rigid or similarity transform): the longest column. Otherwise
      // the Frobenius norm, which bounds the operator norm.
      const Mat3 l = b.worldToBone.linear();
      const Vec3 c0 = l.col(0), c1 = l.col(1), c2 = l.col(2);
      const double n0 = length(c0), n1 = length(c1), n2 = length(c2);
      const double tol = 1e-9 * (n0 * n1 + n1 * n2 + n0 * n2);
      const bool orthogonal =
          std::abs(dot(c0, c1)) <= tol && std::abs(dot(c1, c2)) <= tol && std::abs(dot(c0, c2)) <= tol;
      b.stretch = orthogonal ? std::max({n0, n1, n2}) : std::sqrt(n0 * n0 + n1 * n1 + n2 * n2);
    }
    b.box = ub.box;
    b.padded = ub.box;
    b.srcBox = ub.sourceBox;
    b.dstBox = ub.targetBox;
    b.toSrc = BoxMap(b.box, b.srcBox);
    b.toDst = BoxMap(b.box, b.dstBox);
    // Revoxelized parts and advected queries both reach the deformed patch.
    // A box of a side's part, mapped into the unified bone's box (the mapping is per axis
    // and increasing, so the corners map to corners).
    auto takeIn = [&](const Box& sideLocal, const Box& sideBox) {
      b.padded.extend(mapBox(sideLocal.min, sideBox, ub.box));
      b.padded.extend(mapBox(sideLocal.max, sideBox, ub.box));
    };
    // A piece of a split bone keeps to its own slab along y: the part's whole extent, put
    // through the mapping of a thin slab (a helper's sliver), would reach far off.
    auto slab = [](Box s, const BoneRef& ref, const Box& sideBox) {
      if (ref.from > 0 || ref.to < 1) {
        s.min.y = std::max(s.min.y, sideBox.min.y);
        s.max.y = std::min(s.max.y, sideBox.max.y);
      }
      return s;
    };
    auto take = [&](int part, const std::vector<Box>& deformed, const BoneRef& ref, const Box& sideBox) {
      if (part < 0 || deformed.empty() || sideBox.empty() || deformed[part].empty()) return;
      Box s = slab(deformed[part], ref, sideBox);
      if (!s.empty()) takeIn(s, sideBox);
    };
    take(b.srcPart, impl_->srcDeformedBox, ub.source, b.srcBox);
    take(b.dstPart, impl_->dstDeformedBox, ub.target, b.dstBox);
    // The part's solid reaches past its box by the triangles that touch its vertices (a
    // low-poly fox's Spine01 by 11 voxels into the chest): culling it there would leave a
    // hollow inside the union.
    auto solid = [&](int part, const PartFieldSet& side, const BoneRef& ref, const Box& sideBox, double toSide) {
      if (part < 0 || sideBox.empty()) return;
      Box s = side.parts()[part].solidLocal;
      if (s.empty()) return;
      s = slab(s, ref, sideBox);
      if (s.empty()) return;
      // Widening the box by the solid is safe where the mapping does not magnify the part
      // (its own side at its own end, where the unified box is the part's box); where it
      // does, the reach shrinks with the magnification, in the shape's common size.
      double magnify = 1;
      for (int a = 0; a < 3; ++a)
        magnify = std::max(magnify, ub.box.extents()[a] / (sideBox.extents()[a] * toSide));
      const double reach = kSolidReach * length(sideBox.extents()) / magnify;
      for (int a = 0; a < 3; ++a) {
        s.min[a] = std::max(s.min[a], sideBox.min[a] - reach);
        s.max[a] = std::min(s.max[a], sideBox.max[a] + reach);
      }
      takeIn(s, sideBox);
    };
    solid(b.srcPart, src, ub.source, b.srcBox, toSource);
    solid(b.dstPart, dst, ub.target, b.dstBox, toTarget);
    b.padded.min -= Vec3{pad, pad, pad};
    b.padded.max += Vec3{pad, pad, pad};
    const double ek = length(ub.box.extents());
    if (!b.srcBox.empty() && length(b.srcBox.extents()) > 0) b.srcScale = ek / length(b.srcBox.extents());
    if (!b.dstBox.empty() && length(b.dstBox.extents()) > 0) b.dstScale = ek / length(b.dstBox.extents());
    if (b.srcPart < 0) b.weightDst = 1;
    else if (b.dstPart < 0) b.weightDst = 0;
    else b.weightDst = t;
    ev.bones.push_back(b);
    evBone.push_back(static_cast<int>(k));
  }
  if (ev.bones.empty()) throw InputError(s.posePath, "", "no unified bone has geometry at this t");
}

BlendResult runBlend(const BlendSettings& s) {
  auto t0 = std::chrono::steady_clock::now();
  BlendField field(s);
  const BlendField::Impl& F = *field.impl();
  const Evaluator& ev = F.ev;
  const std::vector<int>& evBone = F.evBone;
  const UnifiedFile& uf = F.uf;
  const PoseFile& pose = F.pose;
  const double h = F.h;
  BlendResult res;
  res.t = F.t;
  res.voxelSize = h;
  if (!s.outputPath.empty()) checkReplaceable(s.outputPath, "surface", s.force);
  if (!s.meshPath.empty()) checkReplaceable(s.meshPath, kPlyMarker, s.force);

  // World lattice box of every posed, padded bone box.
  Box world;
  for (const BoneField& b : ev.bones) {
    Mat4 toWorld = inverseAffine(b.worldToBone);
    for (int c = 0; c < 8; ++c)
      world.extend(transformPoint(toWorld, {c & 1 ? b.padded.max.x : b.padded.min.x,
                                            c & 2 ? b.padded.max.y : b.padded.min.y,
                                            c & 4 ? b.padded.max.z : b.padded.min.z}));
  }
  checkVoxelBudget((world.max.x - world.min.x) / h * (world.max.y - world.min.y) / h *
                       (world.max.z - world.min.z) / h,
                   s.voxelBudget, s.posePath, "--voxel-size");
  int lo[3], n[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = static_cast<int>(std::floor(world.min[a] / h / kCoarse)) * kCoarse;
    int hi = static_cast<int>(std::ceil(world.max[a] / h / kCoarse)) * kCoarse;
    n[a] = (hi - lo[a]) / kCoarse + 1;  // coarse points
  }
  // Coarse pass, then the fine voxels of every coarse cell the surface may cross. Each
  // region evaluates only the bones whose culling box reaches it (a handful of the rig's).
  // The band kept, and how far from it a coarse corner may be for its cell to be searched
  // (see below): the field is exact up to each, and found cheaper beyond.
  const double bandReach = (kHalfWidth + 1) * h;
  const double reach = bandReach + 0.5 * kCoarse * std::sqrt(3.0) * h;
  std::vector<float> coarse(size_t(n[0]) * n[1] * n[2]);
  auto cidx = [&](int i, int j, int k) { return (size_t(i) * n[1] + j) * n[2] + k; };
  constexpr int kBlock = 4;  // coarse points per side of a culling block
  const int nb[3] = {(n[0] + kBlock - 1) / kBlock, (n[1] + kBlock - 1) / kBlock,
                     (n[2] + kBlock - 1) / kBlock};
  /// A culling block's indices and the world position of its first coarse point.
  auto blockAt = [&](size_t block, int& bi, int& bj, int& bk) {
    bi = int(block / (size_t(nb[1]) * nb[2])), bj = int(block / nb[2] % nb[1]), bk = int(block % nb[2]);
    return Vec3{double(lo[0] + bi * kBlock * kCoarse), double(lo[1] + bj * kBlock * kCoarse),
                double(lo[2] + bk * kBlock * kCoarse)} * h;
  };
  tbb::parallel_for(0, nb[0] * nb[1] * nb[2], [&](int block) {
    int bi, bj, bk;
    const Vec3 corner = blockAt(size_t(block), bi, bj, bk);
    const double side = (kBlock - 1) * kCoarse * h;
    std::vector<int> near;
    ev.bonesNear(corner + Vec3{side, side, side} * 0.5, side * 0.5 * std::sqrt(3.0), near);
    for (int i = bi * kBlock; i < std::min(n[0], (bi + 1) * kBlock); ++i)
      for (int j = bj * kBlock; j < std::min(n[1], (bj + 1) * kBlock); ++j)
        for (int k = bk * kBlock; k < std::min(n[2], (bk + 1) * kBlock); ++k)
          coarse[cidx(i, j, k)] = static_cast<float>(ev.value(
              Vec3{double(lo[0] + i * kCoarse), double(lo[1] + j * kCoarse), double(lo[2] + k * kCoarse)} * h,
              near.data(), near.size(), nullptr, reach));
  });
  // A fine voxel lies within 2 sqrt(3) voxels (half a coarse cell's diagonal) of a corner;
  // it can be in the written band only if that corner is within the band plus that distance
  // times the field's slope. The slope of a union of distance fields is 1, and the cells
  // are first chosen by that. Bounding-box mapping stretches it and advection bends it, so
  // the band is then followed from cell to cell: a cell whose band voxels touch a neighbour
  // not yet evaluated has that neighbour evaluated too, until the band closes. Only a piece
  // of band lying wholly in cells whose every corner is farther than slope 1 allows is
  // left out. (The earlier rule, slope 2 for every cell and no following, evaluated 1.4x
  // the voxels for the same band on horse -> mannequin.)
  const int nc[3] = {n[0] - 1, n[1] - 1, n[2] - 1};  // cells
  const size_t cells = size_t(std::max(nc[0], 0)) * std::max(nc[1], 0) * std::max(nc[2], 0);
  // Inside or outside at every fine voxel, for filling sealed pockets below: a cell that is
  // not evaluated lies wholly farther from the surface than its corners' values allow, so
  // it takes its first corner's sign; an evaluated cell records each voxel's own.
  SignLattice signs;
  for (int a = 0; a < 3; ++a) signs.lo[a] = lo[a], signs.n[a] = std::max(nc[a], 0) * kCoarse;
  signs.inside.assign(size_t(signs.n[0]) * signs.n[1] * signs.n[2], SignLattice::kOutside);
  tbb::parallel_for(0, std::max(nc[0], 0), [&](int i) {
    for (int j = 0; j < nc[1]; ++j)
      for (int k = 0; k < nc[2]; ++k) {
        if (!(coarse[cidx(i, j, k)] < 0)) continue;
        for (int a = 0; a < kCoarse; ++a)
          for (int b = 0; b < kCoarse; ++b)
            std::fill_n(&signs.inside[signs.index(lo[0] + i * kCoarse + a, lo[1] + j * kCoarse + b,
                                                  lo[2] + k * kCoarse)],
                        kCoarse, SignLattice::kInside);
      }
  });
  std::vector<uint8_t> done(cells, 0);
  struct Work {
    SurfaceBand out;
    std::vector<size_t> next;  // neighbour cells the band reaches
    size_t evaluated = 0;
    std::vector<int> near;
  };
  auto evaluateCell = [&](int i, int j, int k, Work& w) {
    const double cell = kCoarse * h;
    const Vec3 centre = Vec3{double(lo[0] + i * kCoarse), double(lo[1] + j * kCoarse),
                             double(lo[2] + k * kCoarse)} * h + Vec3{cell, cell, cell} * 0.5;
    ev.bonesNear(centre, cell * 0.5 * std::sqrt(3.0), w.near);
    uint32_t touches = 0;  // neighbour directions (di, dj, dk) as bit (di+1)*9 + (dj+1)*3 + dk+1
    for (int a = 0; a < kCoarse; ++a)
      for (int b = 0; b < kCoarse; ++b)
        for (int c = 0; c < kCoarse; ++c) {
          std::array<int, 3> v{lo[0] + i * kCoarse + a, lo[1] + j * kCoarse + b, lo[2] + k * kCoarse + c};
          // Exact within the band (all that is kept), cheaper outside it.
          double val = ev.value(Vec3{double(v[0]), double(v[1]), double(v[2])} * h, w.near.data(),
                                w.near.size(), nullptr, bandReach);
          ++w.evaluated;
          signs.inside[signs.index(v[0], v[1], v[2])] =
              val < 0 ? SignLattice::kInside : SignLattice::kOutside;
          if (!(std::abs(val) <= bandReach)) continue;
          w.out.ijk.push_back(v);
          w.out.values.push_back(static_cast<float>(val));
          const int off[3] = {a, b, c};
          int from[3], to[3];
          for (int x = 0; x < 3; ++x) from[x] = off[x] == 0 ? -1 : 0, to[x] = off[x] == kCoarse - 1 ? 1 : 0;
          for (int di = from[0]; di <= to[0]; ++di)
            for (int dj = from[1]; dj <= to[1]; ++dj)
              for (int dk = from[2]; dk <= to[2]; ++dk) touches |= 1u << ((di + 1) * 9 + (dj + 1) * 3 + dk + 1);
        }
    touches &= ~(1u << 13);  // the cell itself
    for (; touches; touches &= touches - 1) {
      const int d = __builtin_ctz(touches);
      const int a = i + d / 9 - 1, b = j + d / 3 % 3 - 1, c = k + d % 3 - 1;
      if (a >= 0 && b >= 0 && c >= 0 && a < nc[0] && b < nc[1] && c < nc[2])
        w.next.push_back((size_t(a) * nc[1] + b) * nc[2] + c);
    }
  };
  // First the cells slope 1 allows, by plane.
  std::vector<Work> works(std::max(nc[0], 0));
  tbb::parallel_for(0, nc[0], [&](int i) {
    Work& w = works[i];
    for (int j = 0; j < nc[1]; ++j)
      for (int k = 0; k < nc[2]; ++k) {
        float m = 1e30f;
        for (int c = 0; c < 8; ++c)
          m = std::min(m, std::abs(coarse[cidx(i + (c & 1), j + (c >> 1 & 1), k + (c >> 2 & 1))]));
        if (m > reach) continue;
        done[(size_t(i) * nc[1] + j) * nc[2] + k] = 1;  // this plane's own cells
        evaluateCell(i, j, k, w);
      }
  });
  // Then where the band leads, a ring of cells at a time (each ring in index order).
  for (size_t first = 0;;) {
    std::vector<size_t> ring;
    for (size_t x = first; x < works.size(); ++x)
      for (size_t c : works[x].next)
        if (!done[c]) done[c] = 1, ring.push_back(c);
    if (ring.empty()) break;
    std::sort(ring.begin(), ring.end());
    first = works.size();
    constexpr size_t kChunk = 8;  // cells per task
    const size_t chunks = (ring.size() + kChunk - 1) / kChunk;
    works.resize(first + chunks);
    tbb::parallel_for(size_t(0), chunks, [&](size_t q) {
      Work& w = works[first + q];
      for (size_t x = q * kChunk; x < std::min(ring.size(), (q + 1) * kChunk); ++x) {
        const size_t c = ring[x];
        evaluateCell(int(c / (size_t(nc[1]) * nc[2])), int(c / nc[2] % nc[1]), int(c % nc[2]), w);
      }
    });
  }
  SurfaceBand band;
  band.voxelSize = h;
  band.halfWidth = kHalfWidth;
  for (const Work& w : works) band.append(w.out);
  if (band.ijk.empty()) throw InputError(s.posePath, "", "the blended surface is empty at this t");
  res.evaluated = coarse.size();
  for (const Work& w : works) res.evaluated += w.evaluated;
  res.bandVoxels = band.ijk.size();
  if (!s.keepPockets) res.pocketVoxels = fillPockets(band, signs);
  if (!s.keepSpecks) res.specks = removeSpecks(band);

  // Points of the output (mesh vertices, colour-grid voxels) are handled by the culling
  // block of the lattice they fall in: each block's bones near it are found once (every
  // bone tested at every vertex was 3 % of a frame's CPU).
  const double blockSide = kBlock * kCoarse * h;
  auto byBlocks = [&](const std::vector<Vec3>& points, const auto& visit) {
    std::vector<std::vector<int>> byBlock(size_t(nb[0]) * nb[1] * nb[2]);
    std::vector<int> outside;  // off the lattice (none expected): every bone
    for (size_t v = 0; v < points.size(); ++v) {
      int b[3];
      bool in = true;
      for (int a = 0; a < 3; ++a) {
        b[a] = static_cast<int>(std::floor((points[v][a] / h - lo[a]) / (kBlock * kCoarse)));
        in = in && b[a] >= 0 && b[a] < nb[a];
      }
      if (in) byBlock[(size_t(b[0]) * nb[1] + b[1]) * nb[2] + b[2]].push_back(static_cast<int>(v));
      else outside.push_back(static_cast<int>(v));
    }
    tbb::parallel_for(size_t(0), byBlock.size(), [&](size_t block) {
      if (byBlock[block].empty()) return;
      int bi, bj, bk;
      const Vec3 centre = blockAt(block, bi, bj, bk) + Vec3{blockSide, blockSide, blockSide} * 0.5;
      std::vector<int> near;
      ev.bonesNear(centre, blockSide * 0.5 * std::sqrt(3.0), near);
      for (int v : byBlock[block]) visit(v, near.data(), near.size());
    });
    for (int v : outside) visit(v, nullptr, ev.bones.size());
  };

  // Base colours: each side's character read again with its colours, its patches indexed.
  std::unique_ptr<PartColours> srcColours, dstColours;
  if (s.colours) {
    // Revoxelized parts are the skinned patches carried back to their bones: so are the
    // patches their colours are looked up on.
    const bool skinned = s.mode == "revoxelize";
    // Colour is a finish, never a reason to fail a frame: a side whose character cannot
    // be read again (parts made in memory, a moved source) leaves the mesh coloured by part.
    try {
      bothSides([&] { srcColours = std::make_unique<PartColours>(uf.sourceRig, F.src, skinned ? &pose.source.world : nullptr); },
                [&] { dstColours = std::make_unique<PartColours>(uf.targetRig, F.dst, skinned ? &pose.target.world : nullptr); });
      res.warnings = srcColours->warnings();
      for (const std::string& w : dstColours->warnings()) res.warnings.push_back(w);
    } catch (const InputError& e) {
      res.warnings.push_back(std::string("no base colours (coloured by part): ") + e.what());
      srcColours.reset();
      dstColours.reset();
    }
  }
  /// The lerped base colour at world points, from the bone of each one's minimum.
  SurfaceColours colourOf;
  if (srcColours)
    colourOf = [&](const std::vector<Vec3>& points, std::vector<Vec3>& out) {
      out.assign(points.size(), Vec3{});
      byBlocks(points, [&](int v, const int* near, size_t n) {
        int arg = 0;
        ev.value(points[v], near, n, &arg);
        out[v] = ev.colour(size_t(arg), points[v], *srcColours, *dstColours);
      });
    };

  SurfaceMesh mesh;
  char tbuf[32];
  std::snprintf(tbuf, sizeof tbuf, "%.6g", res.t);
  writeSurface(s.outputPath, band,
               {{"t", tbuf}, {"frame", std::to_string(pose.frame)}, {"source", uf.sourceName},
                {"target", uf.targetName}, {"mode", s.mode}, {"pose", s.posePath}},
               s.meshPath.empty() ? nullptr : &mesh, s.colourGrid ? colourOf : SurfaceColours());
  if (!s.meshPath.empty()) {
    PlyMesh ply;
    ply.positions = mesh.positions;
    ply.triangles = mesh.triangles;
    ply.labels.resize(mesh.positions.size());
    if (srcColours) ply.colors.resize(mesh.positions.size());
    // Each vertex's label is the bone of the minimum (its unified bone index: colours stay
    // put across frames); its colour that bone's lerped base colour.
    byBlocks(mesh.positions, [&](int v, const int* near, size_t n) {
      int arg = 0;
      ev.value(mesh.positions[v], near, n, &arg);
      ply.labels[v] = evBone[arg];
      if (srcColours)
        ply.colors[v] = linearToSrgb8(ev.colour(size_t(arg), mesh.positions[v], *srcColours, *dstColours));
    });
    if (!srcColours)
      for (int l : ply.labels) ply.colors.push_back(partColor(l));
    writePly(s.meshPath, ply, "blended " + uf.sourceName + " -> " + uf.targetName + " t=" + tbuf);
    res.meshTriangles = mesh.triangles.size();
  }
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace charmix
