#include "core/pose.h"

#include "core/clip_sampler.h"

namespace charmix {

namespace {
Mat4 fromFrame(const Mat3& f, Vec3 head) {
  Mat4 m;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) m.m[c][r] = f.m[c][r];
  m.m[3][0] = head.x;
  m.m[3][1] = head.y;
  m.m[3][2] = head.z;
  return m;
}
}  // namespace

std::vector<Mat4> restTransforms(const Skeleton& sk) {
  std::vector<Mat4> out;
  out.reserve(sk.bones.size());
  for (const Bone& b : sk.bones) out.push_back(fromFrame(b.frame, b.head));
  return out;
}

std::vector<Mat4> identityDeltas(size_t n) { return std::vector<Mat4>(n); }

std::vector<Mat4> posedTransforms(const Skeleton& sk, const std::vector<Mat4>& deltas) {
  std::vector<Mat4> rest = restTransforms(sk);
  std::vector<Mat4> posed(sk.bones.size());
  for (size_t i = 0; i < sk.bones.size(); ++i) {  // parents come first
    int p = sk.bones[i].parent;
    posed[i] = p >= 0 ? posed[p] * (inverseAffine(rest[p]) * rest[i]) * deltas[i] : rest[i] * deltas[i];
  }
  return posed;
}

std::vector<Mat4> clipDeltas(const Character& ch, const Clip& clip, double time) {
  const Skeleton& sk = ch.skeleton;
  std::vector<Mat4> restNodes = nodeWorldMatrices(ch, sampleClip(ch, Clip{}, 0), nullptr);
  std::vector<Mat4> nodes = nodeWorldMatrices(ch, sampleClip(ch, clip, time), &clip);
  std::vector<Mat4> rest = restTransforms(sk);
  std::vector<Mat4> posed(sk.bones.size()), deltas(sk.bones.size());
  for (size_t i = 0; i < sk.bones.size(); ++i) {
    int node = sk.bones[i].node;
    // The bone frame rides on its joint node: T(t) = J(t) * J_rest^-1 * T_rest.
    posed[i] = nodes[node] * inverseAffine(restNodes[node]) * rest[i];
    int p = sk.bones[i].parent;
    Mat4 base = p >= 0 ? posed[p] * (inverseAffine(rest[p]) * rest[i]) : rest[i];
    deltas[i] = inverseAffine(base) * posed[i];
  }
  return deltas;
}

std::vector<Vec3> skinMesh(const Character& ch, const std::vector<Mat4>& posed) {
  std::vector<Mat4> rest = restTransforms(ch.skeleton);
  std::vector<Mat4> skin(posed.size());
  for (size_t b = 0; b < posed.size(); ++b) skin[b] = posed[b] * inverseAffine(rest[b]);
  std::vector<Vec3> out(ch.mesh.positions.size());
  for (size_t v = 0; v < out.size(); ++v) {
    const SkinInfluences& inf = ch.mesh.influences[v];
    Vec3 p{};
    for (int k = 0; k < kMaxInfluences && inf.bone[k] >= 0; ++k)
      p += transformPoint(skin[inf.bone[k]], inf.rest[k]) * inf.weight[k];
    out[v] = p;
  }
  return out;
}

Mat4 averageTransforms(const std::vector<Mat4>& ts) {
  if (ts.empty()) return Mat4{};
  Quat first = decompose(ts[0]).rotation, sum{0, 0, 0, 0};
  Vec3 t{}, s{};
  for (const Mat4& m : ts) {
    Trs d = decompose(m);
    Quat q = d.rotation;
    if (q.x * first.x + q.y * first.y + q.z * first.z + q.w * first.w < 0) q = {-q.x, -q.y, -q.z, -q.w};
    sum = {sum.x + q.x, sum.y + q.y, sum.z + q.z, sum.w + q.w};
    t += d.translation;
    s += d.scale;
  }
  double n = static_cast<double>(ts.size());
  return toMat4(Trs{t / n, normalize(sum), s / n});
}

Mat4 scaledTranslation(Mat4 m, double ratio) {
  m.m[3][0] *= ratio;
  m.m[3][1] *= ratio;
  m.m[3][2] *= ratio;
  return m;
}

}  // namespace charmix
