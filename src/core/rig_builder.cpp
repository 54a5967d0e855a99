#include "core/rig_builder.h"

#include <algorithm>
#include <cmath>

namespace charmix {
namespace {

constexpr double kContinueCos = 0.9;       // ~25 degrees: "continues the chain"
constexpr double kLeafParentFraction = 0.5;
constexpr double kLoneRootFraction = 0.05;  // of the rest height
constexpr double kLeafOffAxisCos = 0.5;     // 60 degrees

Mat3 orthonormalized(const Mat3& f, Vec3 y) {
  Vec3 x = f.col(0) - y * dot(f.col(0), y);
  if (length(x) < 1e-9) x = cross(y, f.col(2));
  x = normalize(x);
  return Mat3::fromCols(x, y, cross(x, y));
}

int subtreeSize(const Skeleton& sk, int b) {
  int n = 1;
  for (int c : sk.bones[b].children) n += subtreeSize(sk, c);
  return n;
}

}  // namespace

double restHeight(const RestMesh& mesh) {
  if (mesh.positions.empty()) return 0;
  double lo = mesh.positions[0].y, hi = lo;
  for (const Vec3& p : mesh.positions) {
    lo = std::min(lo, p.y);
    hi = std::max(hi, p.y);
  }
  return hi - lo;
}

void completeRig(Character& ch) {
  Skeleton& sk = ch.skeleton;
  RestMesh& mesh = ch.mesh;
  const int nb = sk.size();

  // Labels: the bone of largest weight (influences are sorted by weight).
  mesh.labels.assign(mesh.positions.size(), -1);
  std::vector<std::vector<int>> partVerts(nb);
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    int b = mesh.influences[v].bone[0];
    mesh.labels[v] = b;
    if (b >= 0 && b < nb) partVerts[b].push_back(static_cast<int>(v));
  }

  double height = restHeight(mesh);
  Box all;
  for (const Vec3& p : mesh.positions) all.extend(p);
  const double scale = std::max({height, length(all.extents()), 1e-12});
  const double eps = 1e-6 * scale;

  for (int i = 0; i < nb; ++i) {
    Bone& b = sk.bones[i];
    const Bone* parent = b.parent >= 0 ? &sk.bones[b.parent] : nullptr;
    b.level = parent ? parent->level + 1 : 0;
    const Vec3 incoming = parent ? parent->frame.col(1) : Vec3{0, 1, 0};

    // --- tail
    if (b.children.size() == 1) {
      b.tail = sk.bones[b.children[0]].head;
    } else if (b.children.size() > 1) {
      int best = -1;
      double bestCos = kContinueCos;
      for (int c : b.children) {
        Vec3 d = sk.bones[c].head - b.head;
        if (length(d) <= eps) continue;
        double cs = dot(normalize(d), incoming);
        if (cs > bestCos) bestCos = cs, best = c;
      }
      if (best >= 0) {
        b.tail = sk.bones[best].head;
      } else {
        Vec3 mean{};
        for (int c : b.children) mean += sk.bones[c].head;
        mean = mean / static_cast<double>(b.children.size());
        if (length(mean - b.head) > eps) {
          b.tail = mean;
        } else {
          int big = b.children[0];
          for (int c : b.children)
            if (subtreeSize(sk, c) > subtreeSize(sk, big) && length(sk.bones[c].head - b.head) > eps)
              big = c;
          b.tail = sk.bones[big].head;
        }
      }
    } else {
      // Leaf: along the parent's direction to the far end of the part, unless the part
      // clearly lies elsewhere (an arm leaf straight under a chest): then toward its centroid.
      Vec3 dir = incoming;
      if (!partVerts[i].empty()) {
        Vec3 centroid{};
        for (int v : partVerts[i]) centroid += mesh.positions[v];
        Vec3 c = centroid / static_cast<double>(partVerts[i].size()) - b.head;
        if (length(c) > eps && dot(normalize(c), incoming) < kLeafOffAxisCos) dir = normalize(c);
      }
      double reach = 0;
      for (int v : partVerts[i]) reach = std::max(reach, dot(mesh.positions[v] - b.head, dir));
      if (reach <= eps) {
        reach = parent && parent->length > eps ? kLeafParentFraction * parent->length
                                               : kLoneRootFraction * scale;
      }
      b.tail = b.head + dir * reach;
    }
    b.length = length(b.tail - b.head);

    // --- frame (damped track from the parent's frame)
    Mat3 base = parent ? parent->frame : Mat3{};
    if (b.length <= eps) {
      b.frame = base;
    } else {
      Vec3 y = (b.tail - b.head) / b.length;
      Mat3 r = minimalRotation(incoming, y, base.col(0));
      b.frame = orthonormalized(r * base, y);
    }
  }

  // --- part boxes in bone-local space
  for (int i = 0; i < nb; ++i) {
    Bone& b = sk.bones[i];
    b.part = Box{};
    b.partVertices = static_cast<int>(partVerts[i].size());
    for (int v : partVerts[i]) b.part.extend(sk.toLocal(i, mesh.positions[v]));
  }
}

}  // namespace charmix
