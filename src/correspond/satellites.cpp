#include "correspond/satellites.h"

#include <algorithm>
#include <limits>

namespace charmix {

double segmentDistance(Vec3 p, Vec3 a, Vec3 b) {
  Vec3 ab = b - a;
  double l2 = dot(ab, ab);
  double t = l2 > 0 ? std::clamp(dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
  return length(p - (a + ab * t));
}

Satellites satellites(const Skeleton& sk, const CorrSkeleton& c) {
  Satellites out;
  if (c.bodyRoot < 0) return out;
  const int n = sk.size();
  std::vector<char> under(n, 0), above(n, 0);
  for (int p = c.bodyRoot; p >= 0; p = sk.bones[p].parent) above[p] = 1, out.above.push_back(p);
  for (int i = 0; i < n; ++i)
    under[i] = i == c.bodyRoot || (sk.bones[i].parent >= 0 && under[sk.bones[i].parent]);
  for (int i = 0; i < n; ++i) {
    if (under[i] || above[i]) continue;
    const int p = sk.bones[i].parent;
    if (p >= 0 && !above[p]) continue;  // inside a satellite subtree
    int best = -1;
    double bestDistance = std::numeric_limits<double>::infinity();
    for (int j = 0; j < n; ++j) {
      if (!under[j]) continue;
      double d = segmentDistance(sk.bones[i].head, sk.bones[j].head, sk.bones[j].tail);
      if (d < bestDistance) bestDistance = d, best = j;
    }
    out.tops.push_back({i, best});
    out.solid.push_back(c.nodes[i].subtreeVertices > 0);
  }
  return out;
}


}  // namespace charmix
