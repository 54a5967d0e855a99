#include "voxelize/triangle_bvh.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace charmix {
namespace {

constexpr int kLeafSize = 8;

double boxDistance2(Vec3 lo, Vec3 hi, Vec3 q) {
  double d = 0;
  for (int a = 0; a < 3; ++a) {
    double v = q[a] < lo[a] ? lo[a] - q[a] : (q[a] > hi[a] ? q[a] - hi[a] : 0);
    d += v * v;
  }
  return d;
}

}  // namespace

TriangleBvh::TriangleBvh(std::vector<Vec3> positions, std::vector<std::array<int, 3>> triangles)
    : pos_(std::move(positions)), tris_(std::move(triangles)) {
  order_.resize(tris_.size());
  centroid_.resize(tris_.size());
  for (size_t t = 0; t < tris_.size(); ++t) {
    order_[t] = static_cast<int>(t);
    centroid_[t] = (pos_[tris_[t][0]] + pos_[tris_[t][1]] + pos_[tris_[t][2]]) / 3.0;
  }
  if (!tris_.empty()) {
    nodes_.reserve(2 * tris_.size() / kLeafSize + 2);
    build(0, static_cast<int>(tris_.size()), 0);
  }
}

int TriangleBvh::build(int first, int count, int depth) {
  int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Node n;
  n.first = first;
  n.count = count;
  n.lo = {1e300, 1e300, 1e300};
  n.hi = {-1e300, -1e300, -1e300};
  double area = 0;
  Vec3 weighted{};
  for (int i = first; i < first + count; ++i) {
    const auto& t = tris_[order_[i]];
    for (int k = 0; k < 3; ++k) {
      n.lo = cwiseMin(n.lo, pos_[t[k]]);
      n.hi = cwiseMax(n.hi, pos_[t[k]]);
    }
    Vec3 cr = cross(pos_[t[1]] - pos_[t[0]], pos_[t[2]] - pos_[t[0]]) * 0.5;
    n.normalArea += cr;
    double a = length(cr);
    area += a;
    weighted += centroid_[order_[i]] * a;
  }
  n.center = area > 0 ? weighted / area : (n.lo + n.hi) * 0.5;
  for (int i = first; i < first + count; ++i)
    for (int k = 0; k < 3; ++k)
      n.radius = std::max(n.radius, length(pos_[tris_[order_[i]][k]] - n.center));
  if (count > kLeafSize && depth < 60) {
    Vec3 e = n.hi - n.lo;
    int axis = e.x > e.y ? (e.x > e.z ? 0 : 2) : (e.y > e.z ? 1 : 2);
    int mid = first + count / 2;
    std::nth_element(order_.begin() + first, order_.begin() + mid, order_.begin() + first + count,
                     [&](int a, int b) { return centroid_[a][axis] < centroid_[b][axis]; });
    n.left = build(first, mid - first, depth + 1);
    n.right = build(mid, first + count - mid, depth + 1);
  }
  nodes_[index] = n;
  return index;
}

double TriangleBvh::triangleDistance2(int t, Vec3 q) const {
  const auto& f = tris_[t];
  return pointTriangleDistance2(q, pos_[f[0]], pos_[f[1]], pos_[f[2]]);
}

double TriangleBvh::distance(Vec3 q, int* nearest) const {
  if (nearest) *nearest = -1;
  if (tris_.empty()) return std::numeric_limits<double>::infinity();
  double best = std::numeric_limits<double>::infinity();
  int bestTri = -1;
  // Ties go to the lowest triangle index and only boxes strictly farther than the best are
  // pruned, so the answer does not depend on the visiting order.
  int stack[128];
  int sp = 0;
  stack[sp++] = 0;
  while (sp > 0) {
    const Node& n = nodes_[stack[--sp]];
    if (boxDistance2(n.lo, n.hi, q) > best) continue;
    if (n.left < 0) {
      for (int i = n.first; i < n.first + n.count; ++i) {
        const int t = order_[i];
        double d = triangleDistance2(t, q);
        if (d < best || (d == best && t < bestTri)) {
          best = d;
          bestTri = t;
        }
      }
      continue;
    }
    // Visit the nearer child first so the farther one is pruned more often.
    double dl = boxDistance2(nodes_[n.left].lo, nodes_[n.left].hi, q);
    double dr = boxDistance2(nodes_[n.right].lo, nodes_[n.right].hi, q);
    if (dl < dr) {
      stack[sp++] = n.right;
      stack[sp++] = n.left;
    } else {
      stack[sp++] = n.left;
      stack[sp++] = n.right;
    }
  }
  if (nearest) *nearest = bestTri;
  return std::sqrt(best);
}

double TriangleBvh::windingNumber(Vec3 q, double beta) const {
  if (tris_.empty()) return 0;
  // Near field, Van Oosterom & Strackee: a triangle abc seen from q subtends the solid
  // angle 2 arg(z), z = |a||b||c| + (a.b)|c| + (b.c)|a| + (c.a)|b| + i a.(b x c). The
  // arguments are summed as the product of the z (an atan2 per triangle was half the
  // winding number's time): `turns` counts the whole turns the product's argument
  // wraps, the half-plane tests by sign bit as atan2's own (+0 above, -0 below).
  double pr = 1, pi = 0;
  int turns = 0;
  double dipoles = 0;
  int stack[128];
  int sp = 0;
  stack[sp++] = 0;
  while (sp > 0) {
    const Node& n = nodes_[stack[--sp]];
    Vec3 d = n.center - q;
    double r = length(d);
    if (r > beta * n.radius && n.radius > 0) {
      // Far field: the node acts as a dipole of strength normalArea at its centre.
      dipoles += dot(d, n.normalArea) / (r * r * r);
      continue;
    }
    if (n.left < 0) {
      for (int i = n.first; i < n.first + n.count; ++i) {
        const auto& f = tris_[order_[i]];
        const Vec3 a = pos_[f[0]] - q, b = pos_[f[1]] - q, c = pos_[f[2]] - q;
        const double la = length(a), lb = length(b), lc = length(c);
        const double num = dot(a, cross(b, c));
        const double den = la * lb * lc + dot(a, b) * lc + dot(b, c) * la + dot(c, a) * lb;
        if (num == 0 && den == 0) continue;  // arg 0, and it would zero the product
        const double nr = pr * den - pi * num, ni = pr * num + pi * den;
        const bool up = !std::signbit(pi), zUp = !std::signbit(num), newUp = !std::signbit(ni);
        if (up && zUp && !newUp) ++turns;        // the sum passed +pi
        else if (!up && !zUp && newUp) --turns;  // or -pi
        pr = nr, pi = ni;
      }
      // Back to a magnitude of about 1 (the z scale as the cube of the distances).
      const double m = std::max(std::abs(pr), std::abs(pi));
      if (m > 0) pr /= m, pi /= m;
      continue;
    }
    stack[sp++] = n.left;
    stack[sp++] = n.right;
  }
  const double solid = 2 * (2 * M_PI * turns + std::atan2(pi, pr));
  return (solid + dipoles) / (4 * M_PI);
}

}  // namespace charmix
