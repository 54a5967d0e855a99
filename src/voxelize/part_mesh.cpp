#include "voxelize/part_mesh.h"

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <map>
#include <unordered_map>

namespace charmix {
namespace {

/// Welded vertex ids: positions on one grid cell of size `tol` (or a neighbour's) merge.
std::vector<int> weld(const std::vector<Vec3>& p, double tol, std::vector<Vec3>* unique) {
  std::unordered_map<uint64_t, std::vector<int>> cells;
  auto key = [&](long x, long y, long z) {
    return (uint64_t(x & 0x1fffff) << 42) | (uint64_t(y & 0x1fffff) << 21) | uint64_t(z & 0x1fffff);
  };
  std::vector<int> id(p.size());
  for (size_t i = 0; i < p.size(); ++i) {
    long cx = std::lround(p[i].x / tol), cy = std::lround(p[i].y / tol), cz = std::lround(p[i].z / tol);
    int found = -1;
    for (long dx = -1; dx <= 1 && found < 0; ++dx)
      for (long dy = -1; dy <= 1 && found < 0; ++dy)
        for (long dz = -1; dz <= 1 && found < 0; ++dz) {
          auto it = cells.find(key(cx + dx, cy + dy, cz + dz));
          if (it == cells.end()) continue;
          for (int u : it->second)
            if (length((*unique)[u] - p[i]) <= tol) {
              found = u;
              break;
            }
        }
    if (found < 0) {
      found = static_cast<int>(unique->size());
      unique->push_back(p[i]);
      cells[key(cx, cy, cz)].push_back(found);
    }
    id[i] = found;
  }
  return id;
}

void capBoundaries(PartMesh& m) {
  // Directed boundary edges: an undirected edge used once.
  std::map<std::pair<int, int>, int> uses;
  for (int t = 0; t < m.patchTriangles; ++t)
    for (int k = 0; k < 3; ++k) {
      int a = m.triangles[t][k], b = m.triangles[t][(k + 1) % 3];
      uses[{std::min(a, b), std::max(a, b)}]++;
    }
  std::multimap<int, int> next;  // a -> b along the patch's own orientation
  for (int t = 0; t < m.patchTriangles; ++t)
    for (int k = 0; k < 3; ++k) {
      int a = m.triangles[t][k], b = m.triangles[t][(k + 1) % 3];
      if (uses[{std::min(a, b), std::max(a, b)}] == 1) next.insert({a, b});
    }
  while (!next.empty()) {
    std::vector<int> loop;
    int start = next.begin()->first, v = start;
    while (true) {
      auto it = next.find(v);
      if (it == next.end()) break;
      loop.push_back(v);
      v = it->second;
      next.erase(it);
      if (v == start) break;
    }
    if (loop.size() < 3) continue;
    Vec3 c{};
    for (int u : loop) c += m.positions[u];
    int ci = static_cast<int>(m.positions.size());
    m.positions.push_back(c / static_cast<double>(loop.size()));
    // Reverse the boundary's direction so the cap's orientation matches the patch's.
    for (size_t i = 0; i < loop.size(); ++i)
      m.triangles.push_back({ci, loop[(i + 1) % loop.size()], loop[i]});
    ++m.boundaryLoops;
  }
}

}  // namespace

std::vector<PartMesh> buildPartMeshes(const std::vector<Vec3>& positions,
                                      const std::vector<std::array<int, 3>>& triangles,
                                      const std::vector<int>& labels, int boneCount,
                                      double weldTolerance) {
  std::vector<Vec3> unique;
  std::vector<int> id = weld(positions, weldTolerance, &unique);
  std::vector<PartMesh> parts(boneCount);
  std::vector<std::unordered_map<int, int>> local(boneCount);
  for (const auto& t : triangles) {
    int w[3] = {id[t[0]], id[t[1]], id[t[2]]};
    if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2]) continue;  // collapsed by welding
    int owners[3] = {labels[t[0]], labels[t[1]], labels[t[2]]};
    for (int k = 0; k < 3; ++k) {
      int b = owners[k];
      if (b < 0 || b >= boneCount) continue;
      if ((k > 0 && owners[0] == b) || (k > 1 && owners[1] == b)) continue;  // once per bone
      PartMesh& pm = parts[b];
      std::array<int, 3> lt;
      for (int j = 0; j < 3; ++j) {
        auto [it, fresh] = local[b].try_emplace(w[j], static_cast<int>(pm.positions.size()));
        if (fresh) pm.positions.push_back(unique[w[j]]);
        lt[j] = it->second;
      }
      pm.triangles.push_back(lt);
    }
  }
  for (PartMesh& pm : parts) {
    pm.patchTriangles = static_cast<int>(pm.triangles.size());
    if (pm.patchTriangles > 0) capBoundaries(pm);
  }
  return parts;
}

}  // namespace charmix
