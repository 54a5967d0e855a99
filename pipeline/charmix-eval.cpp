// charmix-eval: measurements of stage outputs (distances, volume, components,
// correspondence accuracy, silhouette IoU) as a table and a charmix.eval/1 JSON report.
#include <cstdio>

#include "core/cli.h"
#include "core/errors.h"
#include "eval/eval.h"

int main(int argc, char** argv) {
  using namespace charmix;
  return guardedMain("charmix-eval", [&] {
    CommandLine cli("charmix-eval",
                    "Measures stage outputs read from files and prints a table (and writes a\n"
                    "JSON report with -o). Surfaces are .ply meshes or .vdb level sets (their\n"
                    "zero crossing). --a alone: area, enclosed volume, components; --a and --b:\n"
                    "also the Chamfer distance both ways (mean, p90, p95, p99, max, share beyond\n"
                    "3 voxels) in world units and voxels; with --drop-pockets the pockets' share\n"
                    "of each area too. --correspondence with --labels: bone-level accuracy against a\n"
                    "charmix.correspondence-labels/1 file. --alpha-a with --alpha-b: silhouette\n"
                    "IoU of two charmix-render EXR frames. --skin CHARACTER in place of --b: the\n"
                    "character skinned by its own --clip at --frame (plain glTF linear blend\n"
                    "skinning, not through the unified rig), e.g. a t=0 blend against its source.\n"
                    "Clip time as charmix-pose: frame / fps, looped, root motion kept.",
                    {},
                    {{"a", "FILE", "", "surface (.ply or .vdb)"},
                     {"b", "FILE", "", "second surface, compared with --a"},
                     {"skin", "CHARACTER", "",
                      "instead of --b: this .glb/.gltf skinned by its own --clip (glTF LBS)"},
                     {"clip", "NAME|#N", "", "the --skin clip (default: the rest pose)"},
                     {"frame", "F", "0", "the --skin frame, 0 or more"},
                     {"fps", "FPS", "30", "frames per second of --frame, as charmix-pose"},
                     {"no-loop", "", "", "do not loop: a frame past the clip's end is an error (exit 2)"},
                     {"root-motion", "MODE", "keep",
                      "keep, or remove the roots' horizontal travel (as charmix-pose)"},
                     {"write-skinned", "FILE.ply", "", "write the --skin mesh"},
                     {"voxel-size", "H", "",
                      "world units per voxel for voxel figures (default: the level set's, else "
                      "1/128 of the largest extent)"},
                     {"samples", "N", "50000", "area-uniform points per surface for distances"},
                     {"scale-a", "S", "1",
                      "multiply --a's positions by S about the origin first (shapes at a common size)"},
                     {"scale-b", "S", "1", "the same for --b"},
                     {"normalise", "", "",
                      "then centre each surface at its bounding box and scale it to unit height"},
                     {"drop-pockets", "", "",
                      "distances between outer surfaces: leave out --a's and --b's sealed inner "
                      "pockets (a --skin reference is always measured from its outer surface)"},
                     {"correspondence", "FILE", "", "correspondence.json to score"},
                     {"labels", "FILE", "", "label file (charmix.correspondence-labels/1)"},
                     {"alpha-a", "EXR", "", "rendered frame"},
                     {"alpha-b", "EXR", "", "rendered frame compared with --alpha-a (same camera)"},
                     {"alpha-threshold", "A", "0.5", "coverage above which a pixel is inside"},
                     {"output", "FILE", "", "JSON report to write (charmix.eval/1)"},
                     {"force", "", "", "replace files charmix did not write"},
                     {"quiet", "", "", "print nothing on success"}});
    if (!cli.parse(argc, argv)) return 0;
    EvalSettings s;
    s.a = cli.value("a");
    s.b = cli.value("b");
    s.skin.character = cli.value("skin");
    s.skin.clip = cli.value("clip");
    s.skin.frame = cli.number("frame", 0, 1e9);
    s.skin.fps = cli.number("fps", 1e-6, 1e6);
    s.skin.loop = !cli.flag("no-loop");
    const std::string rm = cli.value("root-motion");
    if (rm != "keep" && rm != "remove") throw ConfigError("--root-motion: expected keep or remove");
    s.skin.keepRootMotion = rm == "keep";
    s.writeSkinned = cli.value("write-skinned");
    if (cli.given("voxel-size")) s.voxelSize = cli.number("voxel-size", 1e-12, 1e12);
    s.samples = cli.integer("samples", 1, 100000000);
    s.dropPockets = cli.flag("drop-pockets");
    s.scaleA = cli.number("scale-a", 1e-12, 1e12);
    s.scaleB = cli.number("scale-b", 1e-12, 1e12);
    s.normalise = cli.flag("normalise");
    s.correspondence = cli.value("correspondence");
    s.labels = cli.value("labels");
    s.alphaA = cli.value("alpha-a");
    s.alphaB = cli.value("alpha-b");
    s.alphaThreshold = cli.number("alpha-threshold", 1e-6, 1 - 1e-6);
    s.output = cli.value("output");
    s.force = cli.flag("force");
    EvalReport r = runEval(s);
    if (!cli.flag("quiet")) {
      std::fputs(evalTable(r).c_str(), stdout);
      if (!s.writeSkinned.empty()) std::printf("wrote %s\n", s.writeSkinned.c_str());
      if (!s.output.empty()) std::printf("wrote %s\n", s.output.c_str());
    }
    return 0;
  });
}
