#include "eval/surface_distance.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "voxelize/triangle_bvh.h"

namespace charmix {
namespace {

/// The index of the q-quantile (0..1) in `n` sorted values by nearest rank (n > 0).
size_t nearestRank(size_t n, double q) {
  q = std::clamp(q, 0.0, 1.0);
  const size_t k = static_cast<size_t>(std::ceil(q * static_cast<double>(n)));
  return k == 0 ? 0 : std::min(k - 1, n - 1);
}

}  // namespace

std::vector<Vec3> sampleSurface(const EvalSurface& s, int count, uint64_t seed, bool withVertices) {
  std::vector<Vec3> out;
  if (withVertices) out = s.positions;
  std::vector<double> cdf;
  cdf.reserve(s.triangles.size());
  double total = 0;
  for (const auto& t : s.triangles) {
    total +=
        length(cross(s.positions[t[1]] - s.positions[t[0]], s.positions[t[2]] - s.positions[t[0]]));
    cdf.push_back(total);
  }
  if (!(total > 0) || count <= 0) return out;
  // A fixed generator (not std::uniform_*_distribution, whose output differs between
  // standard libraries) so reports are reproducible everywhere.
  std::mt19937_64 rng(seed);
  auto unit = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  out.reserve(out.size() + count);
  for (int i = 0; i < count; ++i) {
    size_t f = std::upper_bound(cdf.begin(), cdf.end(), unit() * total) - cdf.begin();
    f = std::min(f, cdf.size() - 1);
    const auto& t = s.triangles[f];
    double u = unit(), v = unit();
    if (u + v > 1) u = 1 - u, v = 1 - v;  // fold the square onto the triangle
    const Vec3 &a = s.positions[t[0]], &b = s.positions[t[1]], &c = s.positions[t[2]];
    out.push_back(a + (b - a) * u + (c - a) * v);
  }
  return out;
}

DistanceStats pointDistances(const std::vector<Vec3>& points, const EvalSurface& to,
                             double farDistance) {
  DistanceStats st;
  st.farDistance = farDistance > 0 ? farDistance : 0;
  st.samples = static_cast<int>(points.size());
  if (points.empty()) return st;
  TriangleBvh bvh(to.positions, to.triangles);
  std::vector<double> d(points.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, points.size(), 256),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t i = r.begin(); i != r.end(); ++i) d[i] = bvh.distance(points[i]);
                    });
  double sum = 0;
  size_t far = 0;
  for (double x : d) {
    sum += x;
    st.max = std::max(st.max, x);
    far += st.farDistance > 0 && x > st.farDistance;
  }
  st.mean = sum / static_cast<double>(d.size());
  st.farShare = static_cast<double>(far) / static_cast<double>(d.size());
  // One sort serves every quantile.
  std::sort(d.begin(), d.end());
  st.p90 = d[nearestRank(d.size(), 0.90)];
  st.p95 = d[nearestRank(d.size(), 0.95)];
  st.p99 = d[nearestRank(d.size(), 0.99)];
  return st;
}

ChamferDistance chamferDistance(const EvalSurface& a, const EvalSurface& b, int samplesPerSide,
                                double farDistance) {
  ChamferDistance c;
  c.aToB = pointDistances(sampleSurface(a, samplesPerSide, 1), b, farDistance);
  c.bToA = pointDistances(sampleSurface(b, samplesPerSide, 2), a, farDistance);
  return c;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const size_t k = nearestRank(v.size(), q);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

}  // namespace charmix
