// Helpers shared by the voxelize tests: segment a character into a temp folder, voxelize
// it, and measure the union of the part fields against the rest mesh.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/character.h"
#include "io/ply.h"
#include "io/rig_json.h"
#include "io/vdb_parts.h"

namespace charmix::testing {

/// min over parts of the signed distance at a world point.
inline double unionAt(const PartFieldSet& set, Vec3 p) {
  double v = 1e300;
  for (int i = 0; i < static_cast<int>(set.parts().size()); ++i) v = std::min(v, set.sampleWorld(i, p));
  return v;
}

/// Per-vertex |union| in voxels: how far each rest vertex is from the union's zero set.
inline std::vector<double> vertexErrors(const PartFieldSet& set, const std::vector<Vec3>& verts) {
  std::vector<double> e;
  for (const Vec3& v : verts) e.push_back(std::abs(unionAt(set, v)) / set.info().voxelSize);
  return e;
}

inline double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))];
}

}  // namespace charmix::testing
