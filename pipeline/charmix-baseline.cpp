// charmix-baseline --method M --source A --target B --t T -o out.vdb [--mesh out.ply]
#include <cstdio>

#include "baseline/baseline.h"
#include "core/cli.h"
#include "core/errors.h"

int main(int argc, char** argv) {
  using namespace charmix;
  return guardedMain("charmix-baseline", [&] {
    CommandLine cli(
        "charmix-baseline",
        "Interpolates two characters without their rigs, for comparison with charmix-blend\n"
        "(paper §8): both whole-body SDFs on one lattice, aligned at the body root and scaled\n"
        "by rest height, interpolated at t and placed back at the lerped root and height.\n"
        "Methods: sdf-lerp (lerp of the two SDFs), levelset-morph (OpenVDB LevelSetMorphing,\n"
        "t = share of the wrong-side volume covered; where the front stalls, a lerp into the\n"
        "target finishes the way), conv-wasserstein (convolutional\n"
        "Wasserstein barycentre of the two volumes, Solomon et al. 2015), reference (the\n"
        "source alone at its own voxel size: what the others are measured against).\n"
        "A and B are character files (.glb, .gltf, .obj) or segment output folders/rig.json.",
        {},
        {{"method", "M", "", "sdf-lerp, levelset-morph, conv-wasserstein or reference (required)"},
         {"source", "A", "", "source character or segment output (required)"},
         {"target", "B", "", "target character or segment output (required but for reference)"},
         {"t", "T", "0", "interpolation step in [0, 1]"},
         {"output", "OUT.vdb", "", "level set output, grid 'surface' (required)"},
         {"mesh", "OUT.ply", "", "also write the surface mesh"},
         {"report", "REPORT.json", "", "write settings, timings and iteration counts"},
         {"resolution", "N", "", "lattice points per rest height (default: 64 for "
                                 "conv-wasserstein, 96 otherwise)"},
         {"voxelize-resolution", "N", "128", "resolution for characters voxelized here"},
         {"sigma", "S", "1", "conv-wasserstein kernel sigma (entropic blur), voxels"},
         {"iterations", "N", "400", "conv-wasserstein Sinkhorn iterations at most"},
         {"force", "", "", "replace existing files that charmix did not write"},
         {"quiet", "", "", "print nothing on success"}});
    if (!cli.parse(argc, argv)) return 0;
    if (!cli.given("method")) throw ConfigError("--method is required");
    if (!cli.given("output")) throw ConfigError("-o OUT.vdb is required");
    BaselineSettings s;
    s.method = cli.value("method");
    s.source = cli.value("source");
    s.target = cli.value("target");
    if (s.method == "reference" && !s.target.empty())
      throw ConfigError("--target: not used by --method reference");
    s.t = cli.number("t", 0, 1);
    s.outputPath = cli.value("output");
    s.meshPath = cli.value("mesh");
    s.reportPath = cli.value("report");
    if (cli.given("resolution")) s.resolution = cli.integer("resolution", 16, 512);
    s.voxelizeResolution = cli.integer("voxelize-resolution", 32, 512);
    s.sigma = cli.number("sigma", 0.25, 1000);
    s.iterations = cli.integer("iterations", 1, 100000);
    s.force = cli.flag("force");
    BaselineResult r = runBaseline(s);
    if (!cli.flag("quiet")) {
      std::printf("%s t=%g: lattice %dx%dx%d, voxel %.4g, load %.2f s, method %.2f s", s.method.c_str(),
                  r.t, r.lattice[0], r.lattice[1], r.lattice[2], r.voxelSize, r.loadSeconds, r.methodSeconds);
      if (s.method == "conv-wasserstein") std::printf(" (%d iterations, sigma %.2f voxels)", r.iterations, r.sigma);
      if (s.method == "levelset-morph")
        std::printf(" (T* %.2f, advected %.2f, %d CFL steps, residual %.2f voxels%s, lerp from t=%.3f)",
                    r.morphTotalTime, r.morphTime, r.iterations, r.morphResidual,
                    r.morphConverged ? "" : ", stalled", r.morphFinishT);
      std::printf(", %zu band voxels, %.2f s\nwrote %s\n", r.bandVoxels, r.seconds, s.outputPath.c_str());
      if (!s.meshPath.empty()) std::printf("wrote %s\n", s.meshPath.c_str());
    }
    return 0;
  });
}
