// The shot parser (shot/shot_file.h) on arbitrary bytes. Character paths in a shot must
// exist; a fuzzed shot can only name files that happen to, so most inputs stop at the
// first file check, after the YAML and key validation this target is for; the seeds name
// a.glb and b.glb, which exist beside the shot.
#include "fuzz_target.h"
#include "shot/shot_file.h"

CHARMIX_FUZZ_TARGET({
  static const bool characters = [] {
    charmix::fuzz::writeInput("a.glb", reinterpret_cast<const uint8_t*>("glTF"), 4);
    charmix::fuzz::writeInput("b.glb", reinterpret_cast<const uint8_t*>("glTF"), 4);
    return true;
  }();
  (void)characters;
  charmix::loadShot(charmix::fuzz::writeInput("shot.yaml", data, size));
})
