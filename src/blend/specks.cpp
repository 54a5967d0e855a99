#include "blend/specks.h"

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

namespace charmix {

size_t removeSpecks(SurfaceBand& band) {
  const double h = band.voxelSize;
  if (band.ijk.empty()) return 0;
  // Voxels by key (21 bits an axis from the band's least index: the voxel budget keeps a
  // lattice far under 2^21 voxels a side), sorted.
  std::array<int, 3> lo = band.ijk[0];
  for (const auto& v : band.ijk)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], v[a]);
  auto key = [&](const std::array<int, 3>& v) {
    auto at = [&](int a) { return uint64_t(uint32_t(v[a] - lo[a])) & ((uint64_t(1) << 21) - 1); };
    return at(0) << 42 | at(1) << 21 | at(2);
  };
  std::vector<std::pair<uint64_t, int>> byKey(band.ijk.size());
  for (size_t i = 0; i < band.ijk.size(); ++i) byKey[i] = {key(band.ijk[i]), static_cast<int>(i)};
  std::sort(byKey.begin(), byKey.end());
  auto find = [&](const std::array<int, 3>& v) {
    const uint64_t k = key(v);
    auto it = std::lower_bound(byKey.begin(), byKey.end(), std::make_pair(k, -1));
    return it != byKey.end() && it->first == k ? it->second : -1;
  };
  std::vector<char> seen(band.ijk.size(), 0);
  std::vector<int> piece, stack;
  size_t removed = 0;
  for (size_t s = 0; s < band.ijk.size(); ++s) {
    if (seen[s] || !(band.values[s] < 0)) continue;
    // The 6-connected inside voxels about s, as far as kSpeckVoxels + 1 of them.
    piece.clear();
    stack.assign(1, static_cast<int>(s));
    seen[s] = 1;
    bool speck = true;
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      piece.push_back(v);
      if (!(band.values[v] > -0.5 * h)) speck = false;
      for (int d = 0; d < 6; ++d) {
        std::array<int, 3> n = band.ijk[v];
        n[d / 2] += d % 2 ? 1 : -1;
        const int u = find(n);
        if (u < 0) {
          speck = false;  // beside a voxel not in the band
          continue;
        }
        if (band.values[u] < 0 && !seen[u]) seen[u] = 1, stack.push_back(u);
      }
    }
    if (!speck || piece.size() > size_t(kSpeckVoxels)) continue;
    for (int v : piece) band.values[v] = -band.values[v];
    ++removed;
  }
  return removed;
}

}  // namespace charmix
