// Voxelize timing report: every shared character at 128 and 256 voxels, 1 and 2 threads,
// against a baseline measured in the same run: plain OpenVDB meshToLevelSet of the same
// per-bone patches (no closing, no robust sign). Prints a Markdown table.
// Run: scripts/build bench && build/bench/bench/voxelize_bench [characters folder]
#include <tbb/global_control.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "openvdb_baseline.h"
#include "segment/segment.h"
#include "voxelize/voxelize.h"

namespace fs = std::filesystem;
using namespace charmix;

int main(int argc, char** argv) {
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
          base = std::min(base, openvdbPartsBaseline(sr.rigPath, res).seconds);
        }
        std::printf("| %s | %d | %d | %.3f | %.1f | %.3f | %.2f |\n", d.filename().c_str(), res,
                    threads, best, r.memoryBytes / 1048576.0, base, best / base);
        std::fflush(stdout);
      }
  }
  fs::remove_all(tmp);
}
