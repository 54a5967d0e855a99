#include "eval/surface_distance.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "core/skeleton.h"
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

namespace {

/// Area-uniform points on `s` and the triangle each lies on.
void samplesOn(const EvalSurface& s, int count, uint64_t seed, std::vector<Vec3>& out,
               std::vector<int>* triangleOf) {
  std::vector<double> cdf;
  cdf.reserve(s.triangles.size());
  double total = 0;
  for (const auto& t : s.triangles) {
    total +=
        length(cross(s.positions[t[1]] - s.positions[t[0]], s.positions[t[2]] - s.positions[t[0]]));
    cdf.push_back(total);
  }
  if (!(total > 0) || count <= 0) return;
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
    if (triangleOf) triangleOf->push_back(static_cast<int>(f));
  }
}

}  // namespace

std::vector<Vec3> sampleSurface(const EvalSurface& s, int count, uint64_t seed, bool withVertices) {
  std::vector<Vec3> out;
  if (withVertices) out = s.positions;
  samplesOn(s, count, seed, out, nullptr);
  return out;
}

std::vector<Vec3> sampleOuterSurface(const EvalSurface& s, int count, uint64_t seed,
                                     double* innerShare) {
  std::vector<Vec3> all;
  std::vector<int> tri;
  samplesOn(s, count, seed, all, &tri);
  if (innerShare) *innerShare = 0;
  if (all.empty()) return all;
  Box box;
  for (const Vec3& p : s.positions) box.extend(p);
  // Far below any feature a frame resolves (a voxel is 1/128 of the height and more), far
  // above the winding number's rounding.
  const double eps = 1e-4 * length(box.extents());
  TriangleBvh bvh(s.positions, s.triangles);
  std::vector<uint8_t> keep(all.size(), 0);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, all.size()), [&](const auto& r) {
    for (size_t i = r.begin(); i != r.end(); ++i) {
      const auto& t = s.triangles[tri[i]];
      const Vec3 n = cross(s.positions[t[1]] - s.positions[t[0]], s.positions[t[2]] - s.positions[t[0]]);
      const double len = length(n);
      if (!(len > 0)) continue;
      const Vec3 off = n * (eps / len);
      // On the outer surface one side is outside the solid; inside the solid (a limb
      // pushed into the body by skinning) both sides are in.
      const double w = std::min(bvh.windingNumber(all[i] + off), bvh.windingNumber(all[i] - off));
      keep[i] = w < 0.5;
    }
  });
  std::vector<Vec3> out;
  for (size_t i = 0; i < all.size(); ++i)
    if (keep[i]) out.push_back(all[i]);
  if (innerShare) *innerShare = 1.0 - double(out.size()) / double(all.size());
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
                                double farDistance, bool bOuterOnly) {
  ChamferDistance c;
  c.aToB = pointDistances(sampleSurface(a, samplesPerSide, 1), b, farDistance);
  c.bToA = pointDistances(bOuterOnly ? sampleOuterSurface(b, samplesPerSide, 2, &c.bInnerShare)
                                     : sampleSurface(b, samplesPerSide, 2),
                          a, farDistance);
  return c;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const size_t k = nearestRank(v.size(), q);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

}  // namespace charmix
