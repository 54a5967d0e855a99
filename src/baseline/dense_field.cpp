#include "baseline/dense_field.h"

#include <algorithm>
#include <cmath>

namespace charmix {

DenseField DenseField::make(std::array<int, 3> n, Vec3 origin, double spacing, float fill) {
  DenseField f;
  f.n = n;
  f.origin = origin;
  f.spacing = spacing;
  f.values.assign(f.size(), fill);
  return f;
}

double DenseField::sample(Vec3 p, double outside) const {
  Vec3 g = (p - origin) / spacing;
  int c[3];
  double w[3];
  for (int a = 0; a < 3; ++a) {
    if (!(g[a] >= 0) || g[a] > n[a] - 1) return outside;
    c[a] = std::min(static_cast<int>(std::floor(g[a])), n[a] - 2);
    w[a] = g[a] - c[a];
  }
  double v = 0;
  for (int corner = 0; corner < 8; ++corner) {
    int di = corner & 1, dj = corner >> 1 & 1, dk = corner >> 2 & 1;
    double wt = (di ? w[0] : 1 - w[0]) * (dj ? w[1] : 1 - w[1]) * (dk ? w[2] : 1 - w[2]);
    if (wt != 0) v += wt * values[index(c[0] + di, c[1] + dj, c[2] + dk)];
  }
  return v;
}

}  // namespace charmix
