// Voxelize timing report: every shared character at 128 and 256 voxels, 1 and 2 threads,
// against a baseline measured in the same run: plain OpenVDB meshToLevelSet of the same
// per-bone patches (no closing, no robust sign). Prints a Markdown table.
// Run: scripts/build bench && build/bench/bench/voxelize_bench [characters folder]
#include <openvdb/openvdb.h>
#include <openvdb/tools/MeshToVolume.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "io/ply.h"
#include "io/rig_json.h"
#include "segment/segment.h"
#include "voxelize/voxelize.h"

namespace fs = std::filesystem;
using namespace charmix;

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// Baseline: meshToLevelSet of each bone's patch in its bone frame, 3-voxel band.
double baseline(const std::string& rigPath, int resolution) {
  RigFile rig = readRigJson(rigPath);
  PlyMesh ply = readPly(rigMeshPath(rigPath, rig));
  Vec3 e = rig.bounds.extents();
  double h = std::max({e.x, e.y, e.z}) / resolution;
  double t0 = now();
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
  }
  return now() - t0;
}

}  // namespace

int main(int argc, char** argv) {
  openvdb::initialize();
  std::string chars = argc > 1 ? argv[1] : std::string(CHARMIX_TEST_DATA) + "/characters";
  fs::path tmp = fs::temp_directory_path() / "charmix-voxelize-bench";
  fs::create_directories(tmp);
  std::printf("| character | res | threads | charmix s | grids MiB | baseline s | ratio |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  std::vector<fs::path> dirs;
  for (const auto& d : fs::directory_iterator(chars))
    if (d.is_directory()) dirs.push_back(d.path());
  std::sort(dirs.begin(), dirs.end());
  for (const fs::path& d : dirs) {
    std::string file;
    for (const auto& f : fs::directory_iterator(d))
      if (f.path().extension() == ".glb" || f.path().extension() == ".gltf") file = f.path().string();
    if (file.empty()) continue;
    SegmentSettings seg;
    seg.input = file;
    seg.outputDir = (tmp / d.filename()).string();
    seg.preview = false;
    seg.force = true;
    SegmentResult sr = runSegment(seg);
    for (int res : {128, 256})
      for (int threads : {1, 2}) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
        VoxelizeSettings vs;
        vs.rigPath = sr.rigPath;
        vs.outputPath = (tmp / d.filename() / "parts.vdb").string();
        vs.resolution = res;
        vs.force = true;
        double best = 1e9, base = 1e9;
        VoxelizeResult r;
        for (int rep = 0; rep < 2; ++rep) {  // best of two
          r = runVoxelize(vs);
          best = std::min(best, r.seconds);
          base = std::min(base, baseline(sr.rigPath, res));
        }
        std::printf("| %s | %d | %d | %.3f | %.1f | %.3f | %.2f |\n", d.filename().c_str(), res,
                    threads, best, r.memoryBytes / 1048576.0, base, best / base);
        std::fflush(stdout);
      }
  }
  fs::remove_all(tmp);
}
