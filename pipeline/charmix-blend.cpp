// charmix-blend --pose pose.json --t T -o frame.vdb [--mesh frame.ply]
#include <cstdio>

#include "blend/blend.h"
#include "core/cli.h"
#include "core/errors.h"
#include "core/voxel_budget.h"

int main(int argc, char** argv) {
  using namespace charmix;
  return guardedMain("charmix-blend", [&] {
    CommandLine cli(
        "charmix-blend",
        "Blends the two characters' part SDFs around the posed unified skeleton (paper §7)\n"
        "and writes the in-between character as a level set (grid 'surface') and a mesh.",
        {},
        {{"pose", "POSE.json", "", "pose from charmix-pose (required)"},
         {"output", "FRAME.vdb", "", "level set output (required), with grid 'albedo' (base "
                                     "colours, linear RGB)"},
         {"t", "T", "", "interpolation step (default: the unified skeleton's)"},
         {"mesh", "FRAME.ply", "", "also write the surface mesh, its vertex colours the lerped base "
                                        "colours (8-bit sRGB), property bone the unified bone"},
         {"part-colours", "", "", "colour the mesh by unified bone instead of base colour (and "
                                  "write no colour grid)"},
         {"no-colour-grid", "", "", "write the level set alone, without its grid 'albedo'"},
         {"source-parts", "PARTS.vdb", "", "source part fields (default: beside its rig.json)"},
         {"target-parts", "PARTS.vdb", "", "target part fields (default: beside its rig.json)"},
         {"mode", "MODE", "revoxelize", "deformed parts: revoxelize (skinned parts voxelized "
                                      "again), rigid, or advect (query points moved by a "
                                      "fitted displacement; far off under large bends)"},
         {"smooth-union", "K", "0", "smooth union of parts at joints, radius K output voxels"},
         {"voxel-size", "H", "", "world voxel size (default: lerp of the parts' sizes); fix it "
                                 "for a shot"},
         {"voxel-budget", "N", "", voxelBudgetHelp()},
         {"keep-specks", "", "", "keep solid pieces thinner than a voxel (removed by default)"},
         {"keep-pockets", "", "", "keep sealed inner pockets where parts' caps cross (filled "
                                  "by default)"},
         {"force", "", "", "replace existing files that charmix did not write"},
         {"quiet", "", "", "print nothing on success"}});
    if (!cli.parse(argc, argv)) return 0;
    if (!cli.given("pose")) throw ConfigError("--pose POSE.json is required");
    if (!cli.given("output")) throw ConfigError("-o FRAME.vdb is required");
    BlendSettings s;
    s.posePath = cli.value("pose");
    s.outputPath = cli.value("output");
    s.meshPath = cli.value("mesh");
    if (cli.given("t")) s.t = cli.number("t", 0, 1);
    s.sourceParts = cli.value("source-parts");
    s.targetParts = cli.value("target-parts");
    s.mode = cli.value("mode");
    if (cli.given("smooth-union")) s.smoothUnion = cli.number("smooth-union", 0, 64);
    if (cli.given("voxel-size")) s.voxelSize = cli.number("voxel-size", 1e-9, 1e9);
    s.voxelBudget = cli.given("voxel-budget") ? cli.number("voxel-budget", 1, 1e18)
                                              : defaultVoxelBudget();
    s.keepSpecks = cli.flag("keep-specks");
    s.keepPockets = cli.flag("keep-pockets");
    s.force = cli.flag("force");
    s.colours = !cli.flag("part-colours");
    s.colourGrid = !cli.flag("no-colour-grid");
    BlendResult r = runBlend(s);
    if (!cli.flag("quiet")) {
      for (const std::string& w : r.warnings) std::fprintf(stderr, "charmix-blend: warning: %s\n", w.c_str());
      std::printf("t=%g voxel %.4g: %zu samples, %zu band voxels, %zu pocket voxels filled, %zu specks "
                  "removed, %zu triangles, %.2f s\nwrote %s\n",
                  r.t, r.voxelSize, r.evaluated, r.bandVoxels, r.pocketVoxels, r.specks,
                  r.meshTriangles, r.seconds,
                  s.outputPath.c_str());
      if (!s.meshPath.empty()) std::printf("wrote %s\n", s.meshPath.c_str());
    }
    return 0;
  });
}
