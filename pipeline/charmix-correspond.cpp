// charmix-correspond SRC/rig.json DST/rig.json -o correspondence.json: bone pairs (paper §4).
#include <cstdio>

#include "core/cli.h"
#include "core/errors.h"
#include "correspond/correspond.h"

int main(int argc, char** argv) {
  using namespace charmix;
  return guardedMain("charmix-correspond", [&] {
    CommandLine cli(
        "charmix-correspond",
        "Matches the bones of two segmented characters (paper §4: hierarchical\n"
        "recursion with void, then 1-to-many grouping) and writes\n"
        "correspondence.json. Every bone of both skeletons is in exactly one pair.",
        {"SOURCE_RIG", "TARGET_RIG"},
        {{"output", "FILE", "", "correspondence.json to write (required)"},
         {"edit", "EDITS.json", "", "pairs forced by bone name (charmix.correspondence-edits/1)"},
         {"image", "PNG", "", "also draw both characters coloured by pair"},
         {"image-size", "N", "512", "pixels per character panel, 64-4096"},
         {"suggest-edits", "EDITS.json", "",
          "write the edits that would pair limbs both characters lose"},
         {"no-repair", "", "",
          "no repairs: leave limbs both characters lose and heads lost beside a leaf void, "
          "and head chains one bone off their heads (by default repairs force them into "
          "pairs)"},
         {"repair", "", "", "force those into pairs (the default; for scripts)"},
         {"body-parts", "W", "10",
          "weight of the body parts read off each skeleton and its geometry (limbs, fore "
          "or hind, side, head, tail): a pair of parts kept apart or a part lost while the "
          "other character has it costs W; 0 leaves the match to the geometric costs, 0-1000"},
         {"force", "", "", "replace files charmix did not write"},
         {"quiet", "", "", "print nothing on success"}});
    if (!cli.parse(argc, argv)) return 0;
    CorrespondSettings s;
    s.sourceRig = cli.positional()[0];
    s.targetRig = cli.positional()[1];
    s.output = cli.value("output");
    s.edits = cli.value("edit");
    s.image = cli.value("image");
    s.suggestEdits = cli.value("suggest-edits");
    s.imageSize = cli.integer("image-size", 64, 4096);
    s.force = cli.flag("force");
    if (cli.flag("repair") && cli.flag("no-repair"))
      throw ConfigError("--repair and --no-repair contradict each other");
    if (cli.flag("no-repair")) s.costs.repairsOff();
    s.costs.bodyPartWeight = cli.number("body-parts", 0, 1000);
    if (s.output.empty()) throw ConfigError("-o FILE is required");
    CorrespondResult r = runCorrespond(s);
    // A warning, not a report: printed with --quiet too.
    if (!r.lostLimbs.pairs.empty()) {
      std::fprintf(stderr,
                   "charmix-correspond: warning: %zu limb%s void on both characters, so %s from "
                   "the in-between:",
                   r.lostLimbs.pairs.size(), r.lostLimbs.pairs.size() == 1 ? "" : "s",
                   r.lostLimbs.pairs.size() == 1 ? "it vanishes" : "they vanish");
      for (const CorrespondenceEdit& e : r.lostLimbs.pairs)
        std::fprintf(stderr, " %s (source) / %s (target);", e.source.c_str(), e.target.c_str());
      std::fprintf(stderr, " to pair them, %spass --edit with %s\n",
                   s.costs.repairLostLimbs ? "" : "drop --no-repair, or ",
                   s.suggestEdits.empty() ? "these pairs (--suggest-edits writes the file)"
                                          : s.suggestEdits.c_str());
    }
    if (!cli.flag("quiet")) {
      int ones = 0, many = 0, voids = 0;
      for (const auto& p : r.correspondence.pairs)
        (p.kind == "one_to_one" ? ones : p.kind == "one_to_many" ? many : voids)++;
      std::printf("%s (%d bones) -> %s (%d bones): %d one_to_one, %d one_to_many, %d one_to_void\n",
                  r.correspondence.source.name.c_str(), r.correspondence.source.bones,
                  r.correspondence.target.name.c_str(), r.correspondence.target.bones, ones, many,
                  voids);
      if (!s.image.empty()) std::printf("wrote %s\n", s.image.c_str());
      if (!s.suggestEdits.empty()) std::printf("wrote %s\n", s.suggestEdits.c_str());
      std::printf("wrote %s\n", s.output.c_str());
    }
    return 0;
  });
}
