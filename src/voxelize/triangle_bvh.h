/// @file triangle_bvh.h
/// @brief A bounding-volume hierarchy over a triangle soup answering the two questions
/// voxelization asks of every sample: the unsigned distance to the surface and the
/// generalised winding number (inside-ness that stays robust on open, overlapping and
/// self-intersecting meshes), the latter with Barill et al.'s [BDS*18] far-field dipole
/// approximation.
#pragma once

#include <array>
#include <vector>

#include "core/math.h"

namespace charmix {

/// Squared distance from `q` to the triangle abc (Voronoi regions of its vertices, edges
/// and face, in that order; Ericson, Real-Time Collision Detection §5.1.5). Inline: the
/// voxelizer calls it millions of times a part.
inline double pointTriangleDistance2(Vec3 q, Vec3 a, Vec3 b, Vec3 c) {
  Vec3 ab = b - a, ac = c - a, ap = q - a;
  double d1 = dot(ab, ap), d2 = dot(ac, ap);
  auto sq = [](Vec3 v) { return dot(v, v); };
  if (d1 <= 0 && d2 <= 0) return sq(ap);
  Vec3 bp = q - b;
  double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return sq(bp);
  double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return sq(q - (a + ab * (d1 / (d1 - d3))));
  Vec3 cp = q - c;
  double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return sq(cp);
  double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return sq(q - (a + ac * (d2 / (d2 - d6))));
  double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return sq(q - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)))));
  double denom = 1 / (va + vb + vc);
  double v = vb * denom, w = vc * denom;
  return sq(q - (a + ab * v + ac * w));
}

class TriangleBvh {
 public:
  /// @param positions #V points, any consistent space and unit
  /// @param triangles #F index triples into positions
  TriangleBvh(std::vector<Vec3> positions, std::vector<std::array<int, 3>> triangles);

  bool empty() const { return tris_.empty(); }
  /// Unsigned distance from `q` to the nearest triangle (same space and unit as the input).
  double distance(Vec3 q) const { return distance(q, nullptr); }
  /// Same, also giving the index of the nearest triangle (into the input's triangles;
  /// the lowest index among equally near ones).
  double distance(Vec3 q, int* nearest) const;
  /// Generalised winding number at `q`: ~1 inside a closed, outward-oriented surface,
  /// ~0 outside, fractional near holes. `beta` is the far-field accuracy parameter: a node
  /// whose bounding sphere of radius r lies beyond beta*r uses its dipole term.
  double windingNumber(Vec3 q, double beta = 2.0) const;

 private:
  struct Node {
    Vec3 lo, hi;       // bounds
    Vec3 center;       // area-weighted centroid
    Vec3 normalArea;   // sum of area-weighted normals (half the cross products)
    double radius = 0; // of the sphere about `center` that holds the node
    int first = 0, count = 0;  // leaf: triangle range in order_
    int left = -1, right = -1;
  };
  int build(int first, int count, int depth);
  double triangleDistance2(int t, Vec3 q) const;

  std::vector<Vec3> pos_;
  std::vector<std::array<int, 3>> tris_;
  std::vector<int> order_;
  std::vector<Vec3> centroid_;
  std::vector<Node> nodes_;
};

}  // namespace charmix
