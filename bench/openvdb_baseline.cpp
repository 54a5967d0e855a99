#include "openvdb_baseline.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/MeshToVolume.h>

#include <algorithm>
#include <chrono>
#include <mutex>
#include <vector>

#include "io/ply.h"
#include "io/rig_json.h"

namespace charmix {

OpenVdbBaseline openvdbPartsBaseline(const std::string& rigPath, int resolution) {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
  RigFile rig = readRigJson(rigPath);
  PlyMesh ply = readPly(rigMeshPath(rigPath, rig));
  Vec3 e = rig.bounds.extents();
  const double h = std::max({e.x, e.y, e.z}) / resolution;
  OpenVdbBaseline out;
  auto t0 = std::chrono::steady_clock::now();
  for (int b = 0; b < rig.skeleton.size(); ++b) {
    const Bone& bone = rig.skeleton.bones[b];
    std::vector<openvdb::Vec3s> pts;
    std::vector<openvdb::Vec3I> tris;
    std::vector<int> map(ply.positions.size(), -1);
    for (const auto& t : ply.triangles) {
      if (rig.labels[t[0]] != b && rig.labels[t[1]] != b && rig.labels[t[2]] != b) continue;
      openvdb::Vec3I f;
      for (int k = 0; k < 3; ++k) {
        if (map[t[k]] < 0) {
          map[t[k]] = static_cast<int>(pts.size());
          Vec3 l = transpose(bone.frame) * (ply.positions[t[k]] - bone.head) / h;
          pts.push_back(openvdb::Vec3s(float(l.x), float(l.y), float(l.z)));
        }
        f[k] = map[t[k]];
      }
      tris.push_back(f);
    }
    if (tris.empty()) continue;
    // Points are already in index space: a unit transform.
    auto grid = openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(
        *openvdb::math::Transform::createLinearTransform(1.0), pts, tris, 3.0f);
    (void)grid;
    ++out.grids;
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace charmix
