// charmix-unify CORR.json --t T -o unified.json [--export-rig FILE.glb]
#include <cstdio>

#include "core/cli.h"
#include "core/errors.h"
#include "unify/unify.h"

int main(int argc, char** argv) {
  using namespace charmix;
  return guardedMain("charmix-unify", [&] {
    CommandLine cli("charmix-unify",
                    "Builds the unified skeleton at step T from a correspondence and both rigs\n"
                    "(paper §5): constrained, loose and virtual bones whose topology is the same\n"
                    "for every T. --export-rig writes it as a glTF armature with a box per bone.",
                    {"CORRESPONDENCE.json"},
                    {{"output", "UNIFIED.json", "", "unified skeleton file"},
                     {"t", "T", "0.5", "interpolation step, 0 (source) to 1 (target)"},
                     {"source", "RIG.json", "", "source rig (default: the one the correspondence names)"},
                     {"target", "RIG.json", "", "target rig (default: the one the correspondence names)"},
                     {"export-rig", "FILE.glb", "", "also write the unified rig as glTF for animators"},
                     {"force", "", "", "replace existing files that charmix did not write"},
                     {"quiet", "", "", "print nothing on success"}});
    if (!cli.parse(argc, argv)) return 0;
    UnifySettings s;
    s.correspondencePath = cli.positional()[0];
    s.outputPath = cli.value("output");
    s.t = cli.number("t", 0, 1);
    s.sourceRig = cli.value("source");
    s.targetRig = cli.value("target");
    s.exportRig = cli.value("export-rig");
    s.force = cli.flag("force");
    UnifiedFile u = runUnify(s);
    if (!cli.flag("quiet")) {
      int counts[3] = {0, 0, 0};
      for (const UnifiedBone& k : u.skeleton.bones) counts[static_cast<int>(k.type)]++;
      std::printf("%s -> %s at t=%g: %zu unified bones (%d constrained, %d loose, %d virtual)\n",
                  u.sourceName.c_str(), u.targetName.c_str(), s.t, u.skeleton.bones.size(),
                  counts[0], counts[1], counts[2]);
      if (!s.outputPath.empty()) std::printf("wrote %s\n", s.outputPath.c_str());
      if (!s.exportRig.empty()) std::printf("wrote %s\n", s.exportRig.c_str());
    }
    return 0;
  });
}
