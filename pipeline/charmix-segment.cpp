// charmix-segment CHARACTER -o DIR: rig.json, rest.ply and parts.png for one character.
#include <cstdio>
#include <cstdlib>

#include "core/cli.h"
#include "core/errors.h"
#include "core/rig_builder.h"
#include "segment/segment.h"

int main(int argc, char** argv) {
  using namespace charmix;
  return guardedMain("charmix-segment", [&] {
    CommandLine cli("charmix-segment",
                    "Reads a rigged character (.glb, .gltf, or RigNet .obj + _rig.txt), labels each\n"
                    "rest-pose vertex with its bone of largest skin weight and writes DIR/rig.json,\n"
                    "DIR/rest.ply (labelled, vertex colours = base colour) and DIR/parts.png.",
                    {"CHARACTER"},
                    {{"output", "DIR", "", "output folder (required)"},
                     {"no-preview", "", "", "do not write parts.png"},
                     {"preview-size", "N", "512", "preview pixels per view, 64-4096"},
                     {"force", "", "", "replace existing files that charmix did not write"},
                     {"allow-outside-uris", "", "",
                      "read buffer uris that leave the model's folder (also "
                      "CHARMIX_ALLOW_OUTSIDE_URIS=1, which charmix-pose needs for such a model)"},
                     {"quiet", "", "", "print nothing on success"}});
    if (!cli.parse(argc, argv)) return 0;
    if (!cli.given("output")) throw ConfigError("-o DIR is required");
    if (cli.flag("allow-outside-uris")) ::setenv("CHARMIX_ALLOW_OUTSIDE_URIS", "1", 1);
    SegmentSettings s;
    s.input = cli.positional()[0];
    s.outputDir = cli.value("output");
    s.force = cli.flag("force");
    s.preview = !cli.flag("no-preview");
    s.previewSize = cli.integer("preview-size", 64, 4096);
    SegmentResult r = runSegment(s);
    for (const std::string& w : r.warnings) std::fprintf(stderr, "charmix-segment: warning: %s\n", w.c_str());
    if (!cli.flag("quiet")) {
      std::printf("%s: %d bones, %zu vertices, %zu triangles, %zu clips, height %.4g\n",
                  r.character.name.c_str(), r.character.skeleton.size(),
                  r.character.mesh.positions.size(), r.character.mesh.triangles.size(),
                  r.character.clips.size(), restHeight(r.character.mesh));
      std::printf("wrote %s\nwrote %s\n", r.rigPath.c_str(), r.meshPath.c_str());
      if (!r.previewPath.empty()) std::printf("wrote %s\n", r.previewPath.c_str());
    }
    return 0;
  });
}
