// charmix-pose UNIFIED.json [--clip SPEC] --frame F -o pose.json
#include <cstdio>

#include "core/cli.h"
#include "core/errors.h"
#include "pose/pose_stage.h"

int main(int argc, char** argv) {
  using namespace charmix;
  return guardedMain("charmix-pose", [&] {
    CommandLine cli(
        "charmix-pose",
        "Poses the unified skeleton at one frame of a clip and transfers the pose to the\n"
        "source and target characters (paper §6). Without --clip: the rest pose.",
        {"UNIFIED.json"},
        {{"output", "POSE.json", "", "output file (required)"},
         {"clip", "SPEC", "", "source:NAME|#N, target:NAME|#N, or rig:FILE.glb[:NAME|#N]"},
         {"frame", "F", "0", "frame number, 0 or more"},
         {"fps", "FPS", "30", "frames per second (24, 25, 30, ...)"},
         {"no-loop", "", "", "do not loop: a frame past the clip's end is an error (exit 2)"},
         {"root-motion", "MODE", "keep", "keep, or remove the roots' horizontal travel"},
         {"force", "", "", "replace an existing file that charmix did not write"},
         {"quiet", "", "", "print nothing on success"}});
    if (!cli.parse(argc, argv)) return 0;
    if (!cli.given("output")) throw ConfigError("-o POSE.json is required");
    PoseSettings s;
    s.unifiedPath = cli.positional()[0];
    s.outputPath = cli.value("output");
    s.clip = cli.value("clip");
    s.frame = cli.integer("frame", 0, 1 << 30);
    s.fps = cli.number("fps", 1, 1000);
    s.loop = !cli.flag("no-loop");
    std::string rm = cli.value("root-motion");
    if (rm != "keep" && rm != "remove") throw ConfigError("--root-motion: expected keep or remove");
    s.keepRootMotion = rm == "keep";
    s.force = cli.flag("force");
    PoseFile p = runPose(s);
    if (!cli.flag("quiet"))
      std::printf("frame %d (%.3f s of %s), t=%g: %zu unified, %zu source, %zu target bones\nwrote %s\n",
                  p.frame, p.time, p.clip.c_str(), p.t, p.unifiedSide.bones.size(), p.source.bones.size(),
                  p.target.bones.size(), s.outputPath.c_str());
    return 0;
  });
}
