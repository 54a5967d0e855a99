#include "eval/surface_measures.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <tuple>

#include "core/skeleton.h"

namespace charmix {
namespace {

/// Signed volume of the tetrahedron (o, triangle): summed over a closed surface it gives
/// the enclosed volume whatever `o` is; a nearby `o` keeps the terms small (and the sum
/// accurate) for meshes far from the world origin.
double triangleVolume(const EvalSurface& s, const std::array<int, 3>& t, Vec3 o) {
  return dot(s.positions[t[0]] - o, cross(s.positions[t[1]] - o, s.positions[t[2]] - o)) / 6;
}

Vec3 reference(const EvalSurface& s) {
  return s.positions.empty() ? Vec3{} : s.positions[0];
}

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int root(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void join(int a, int b) { parent[root(a)] = root(b); }
};

}  // namespace

double surfaceArea(const EvalSurface& s) {
  double a = 0;
  for (const auto& t : s.triangles)
    a += 0.5 * length(cross(s.positions[t[1]] - s.positions[t[0]],
                            s.positions[t[2]] - s.positions[t[0]]));
  return a;
}

double enclosedVolume(const EvalSurface& s) {
  const Vec3 o = reference(s);
  double v = 0;
  for (const auto& t : s.triangles) v += triangleVolume(s, t, o);
  return v;
}

namespace {

/// Component root of every vertex, after welding (see surfaceComponents).
std::vector<int> componentRoots(const EvalSurface& s) {
  const size_t n = s.positions.size();
  UnionFind uf(n);
  Box b;
  for (const Vec3& p : s.positions) b.extend(p);
  const double tol = std::max(1e-6 * length(b.extents()), 1e-12);
  std::map<std::tuple<long long, long long, long long>, int> weld;
  for (size_t i = 0; i < n; ++i) {
    const Vec3& p = s.positions[i];
    auto key =
        std::make_tuple(std::llround(p.x / tol), std::llround(p.y / tol), std::llround(p.z / tol));
    auto [it, fresh] = weld.try_emplace(key, static_cast<int>(i));
    if (!fresh) uf.join(static_cast<int>(i), it->second);
  }
  for (const auto& t : s.triangles) {
    uf.join(t[1], t[0]);
    uf.join(t[2], t[0]);
  }
  std::vector<int> roots(n);
  for (size_t i = 0; i < n; ++i) roots[i] = uf.root(static_cast<int>(i));
  return roots;
}

std::map<int, double> componentVolumes(const EvalSurface& s, const std::vector<int>& roots) {
  const Vec3 o = reference(s);
  std::map<int, double> volume;
  for (const auto& t : s.triangles) volume[roots[t[0]]] += triangleVolume(s, t, o);
  return volume;
}

}  // namespace

SurfaceComponents surfaceComponents(const EvalSurface& s) {
  std::vector<int> roots = componentRoots(s);
  std::map<int, double> volume = componentVolumes(s, roots);
  SurfaceComponents c;
  // The same rule as withoutPockets: a triangle belongs to a pocket when its component
  // encloses negative volume.
  double total = 0;
  for (const auto& t : s.triangles) {
    const double a = 0.5 * length(cross(s.positions[t[1]] - s.positions[t[0]],
                                        s.positions[t[2]] - s.positions[t[0]]));
    total += a;
    if (volume[roots[t[0]]] < 0) c.pocketArea += a;
  }
  c.pocketAreaShare = total > 0 ? c.pocketArea / total : 0;
  for (const auto& [root, v] : volume) {
    ++c.total;
    (v > 0 ? c.solids : c.pockets) += 1;
    c.volumes.push_back(v);
  }
  std::sort(c.volumes.begin(), c.volumes.end(),
            [](double x, double y) { return std::abs(x) > std::abs(y); });
  return c;
}

EvalSurface withoutPockets(const EvalSurface& s, int* dropped) {
  std::vector<int> roots = componentRoots(s);
  std::map<int, double> volume = componentVolumes(s, roots);
  EvalSurface out;
  out.file = s.file;
  out.voxelSize = s.voxelSize;
  out.positions = s.positions;  // unused vertices are harmless to every measure
  for (const auto& t : s.triangles)
    if (volume[roots[t[0]]] >= 0) out.triangles.push_back(t);
  if (dropped) {
    *dropped = 0;
    for (const auto& [root, v] : volume) *dropped += v < 0;
  }
  return out;
}

}  // namespace charmix
