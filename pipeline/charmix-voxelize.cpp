// charmix-voxelize DIR/rig.json -o DIR/parts.vdb: one level set per bone with geometry.
#include <algorithm>
#include <cstdio>

#include "core/cli.h"
#include "core/errors.h"
#include "core/voxel_budget.h"
#include "voxelize/voxelize.h"

int main(int argc, char** argv) {
  using namespace charmix;
  return guardedMain("charmix-voxelize", [&] {
    CommandLine cli("charmix-voxelize",
                    "Turns each bone's part of a segmented character (rig.json + rest.ply) into a\n"
                    "signed distance field in the bone's rest frame: one OpenVDB level set per bone\n"
                    "with geometry, named after the bone, in PARTS.vdb.",
                    {"RIG.json"},
                    {{"output", "PARTS.vdb", "", "output file (required)"},
                     {"resolution", "N", "128", "voxels across the largest rest extent, 32-512"},
                     {"band", "N", "3", "voxels of exact distance about each part, 1-16"},
                     {"extension", "N", "6", "minimum voxels of eikonal extension, 0-64"},
                     {"max-extension", "N", "32", "maximum voxels of eikonal extension (a quarter of the\n"
                      "                            part's extent between the two), 0-64"},
                     {"voxel-budget", "N", "", voxelBudgetHelp()},
                     {"force", "", "", "replace an existing file that charmix did not write"},
                     {"quiet", "", "", "print nothing on success"}});
    if (!cli.parse(argc, argv)) return 0;
    if (!cli.given("output")) throw ConfigError("-o PARTS.vdb is required");
    VoxelizeSettings s;
    s.rigPath = cli.positional()[0];
    s.outputPath = cli.value("output");
    s.resolution = cli.integer("resolution", 32, 512);
    s.exactBand = cli.integer("band", 1, 16);
    s.minExtension = cli.integer("extension", 0, 64);
    s.maxExtension = cli.integer("max-extension", 0, 64);
    if (s.maxExtension < s.minExtension)
      throw ConfigError("--max-extension must be at least --extension");
    s.voxelBudget = cli.given("voxel-budget") ? cli.number("voxel-budget", 1, 1e18)
                                              : defaultVoxelBudget();
    s.force = cli.flag("force");
    VoxelizeResult r = runVoxelize(s);
    if (!cli.flag("quiet"))
      std::printf("%d part grids (%d bones without geometry, %d holes capped), voxel %.4g, "
                  "%.1f MiB, %.3f s\nwrote %s\n",
                  r.grids, r.partsWithoutGeometry, r.cappedLoops, r.voxelSize,
                  r.memoryBytes / 1048576.0, r.seconds, s.outputPath.c_str());
    return 0;
  });
}
