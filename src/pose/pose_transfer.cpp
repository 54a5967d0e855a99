#include "pose/pose_transfer.h"

#include <map>

#include "core/pose.h"

namespace charmix {

namespace {

const BoneRef& refOf(const UnifiedBone& k, Side side) {
  return side == Side::Source ? k.source : k.target;
}

double unifiedHeight(const TransferInput& in) {
  return in.sourceHeight + (in.targetHeight - in.sourceHeight) * in.unified->t;
}

}  // namespace

std::vector<Mat4> unifiedFromCharacterExact(const TransferInput& in, const UnifiedSkeleton& U,
                                            Side side, const std::vector<Mat4>& d) {
  const Skeleton& C = side == Side::Source ? *in.source : *in.target;
  const double ratio =
      unifiedHeight(in) / (side == Side::Source ? in.sourceHeight : in.targetHeight);
  const std::vector<Mat4> restU = restTransforms(asSkeleton(U));
  const std::vector<Mat4> restC = restTransforms(C);
  const std::vector<Mat4> posedC = posedTransforms(C, d);
  std::vector<Mat4> posed(U.bones.size()), out(U.bones.size());
  for (size_t k = 0; k < U.bones.size(); ++k) {  // parents first
    const BoneRef& r = refOf(U.bones[k], side);
    const int parent = U.bones[k].parent;
    // The bone's rest transform relative to its parent's: posed, the parent's posed
    // transform times it times the delta.
    const Mat4 base = parent >= 0 ? posed[parent] * inverseAffine(restU[parent]) * restU[k] : restU[k];
    posed[k] = r.empty() ? base : posedC[r.bone] * inverseAffine(restC[r.bone]) * restU[k];
    out[k] = scaledTranslation(inverseAffine(base) * posed[k], ratio);
  }
  return out;
}

std::vector<Mat4> characterFromUnified(const TransferInput& in, Side side,
                                       const std::vector<Mat4>& u) {
  const UnifiedSkeleton& U = *in.unified;
  const Skeleton& C = side == Side::Source ? *in.source : *in.target;
  const double ratio =
      (side == Side::Source ? in.sourceHeight : in.targetHeight) / unifiedHeight(in);
  std::map<int, std::vector<int>> pieces;  // character bone -> unified bones, in order
  for (size_t i = 0; i < U.bones.size(); ++i) {
    const BoneRef& r = refOf(U.bones[i], side);
    if (!r.empty()) pieces[r.bone].push_back(static_cast<int>(i));
  }
  Skeleton US = asSkeleton(U);
  // The chain's shape is taken with the translations of its later pieces left out (they
  // move the single bone's head instead, below): a chain whose root motion sits in a
  // later piece (the fox's b_Hip_01 under _rootJoint and b_Root_00) would otherwise swing
  // the single bone toward the displaced tip. Computed once, only if a bone is split.
  std::vector<Mat4> shapeDeltas, posedU, posedFull;
  std::vector<Mat4> out(C.bones.size());
  for (auto& [bone, ks] : pieces) {
    if (ks.size() == 1) {
      out[bone] = scaledTranslation(u[ks[0]], ratio);
      continue;
    }
    // A single bone against a chain: composed rotation, swung onto the posed chord.
    if (posedU.empty()) {
      shapeDeltas = u;
      for (auto& [b, chain] : pieces)
        for (size_t j = 1; j < chain.size(); ++j)
          for (int a = 0; a < 3; ++a) shapeDeltas[chain[j]].m[3][a] = 0;
      posedU = posedTransforms(US, shapeDeltas);
      posedFull = posedTransforms(US, u);
    }
    Mat4 composed;
    for (int k : ks) composed = composed * u[k];
    const UnifiedBone& first = U.bones[ks.front()];
    const UnifiedBone& last = U.bones[ks.back()];
    Vec3 tip = transformPoint(posedU[ks.back()], Vec3{0, last.length, 0});
    Vec3 root = posedU[ks.front()].translation();
    // The first piece's frame before its own delta: parent posed * rest-local.
    Mat4 base = posedU[ks.front()] * inverseAffine(shapeDeltas[ks.front()]);
    Vec3 chord = transpose(base.linear()) * (tip - root);
    Trs c = decompose(composed);
    Mat3 rot = toMat3(c.rotation);
    if (length(chord) > 1e-12 * (first.length + 1e-30)) {
      Vec3 axis = rot * Vec3{0, 1, 0};
      rot = minimalRotation(axis, normalize(chord), rot * Vec3{1, 0, 0}) * rot;
    }
    // The later pieces' own moves, in world (rotations are the same in both posings, so
    // the difference of the chain's spans is exactly what they add), into the head.
    auto span = [&](const std::vector<Mat4>& posed) {
      return posed[ks.back()].translation() - posed[ks.front()].translation();
    };
    Vec3 moved = span(posedFull) - span(posedU);
    Trs d = decompose(u[ks.front()]);
    d.rotation = toQuat(rot);
    d.translation = d.translation + inverseAffine(base).linear() * moved;
    out[bone] = scaledTranslation(toMat4(d), ratio);
  }
  // A bone paired across the hierarchy (a hoof on an IK bone beside the leg, paired with
  // a foot below the other character's shin) hangs in the unified skeleton from a bone
  // that is not its own parent's: its unified delta is relative to that limb bone, so it
  // is carried with it, its own parent's motion taken out.
  const std::vector<Mat4> rest = restTransforms(C);
  for (auto& [bone, ks] : pieces) {
    if (ks.size() != 1 || U.bones[ks[0]].parent < 0) continue;
    const BoneRef& limb = refOf(U.bones[U.bones[ks[0]].parent], side);
    const int parent = C.bones[bone].parent;
    if (limb.empty() || limb.bone == parent || C.isAncestor(limb.bone, bone)) continue;
    const std::vector<Mat4> posed = posedTransforms(C, out);
    const Mat4 wanted =
        posed[limb.bone] * inverseAffine(rest[limb.bone]) * rest[bone] * out[bone];
    const Mat4 base =
        parent >= 0 ? posed[parent] * inverseAffine(rest[parent]) * rest[bone] : rest[bone];
    out[bone] = inverseAffine(base) * wanted;
  }
  return out;
}

void removeRootMotion(const Skeleton& sk, std::vector<Mat4>& deltas) {
  for (int i = 0; i < sk.size(); ++i) {
    if (sk.bones[i].parent >= 0) continue;
    Vec3 w = sk.bones[i].frame * deltas[i].translation();  // delta translation in world
    w.x = 0;
    w.z = 0;
    Vec3 l = transpose(sk.bones[i].frame) * w;
    deltas[i].m[3][0] = l.x;
    deltas[i].m[3][1] = l.y;
    deltas[i].m[3][2] = l.z;
  }
}

}  // namespace charmix
