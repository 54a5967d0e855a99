// The glTF reader (io/gltf_reader.h) on arbitrary bytes, as .glb when they start with the
// binary magic and as .gltf (JSON) otherwise, with its colours (materials, textures,
// images: the path charmix-segment takes).
#include <cstring>

#include "fuzz_target.h"
#include "io/gltf_reader.h"

CHARMIX_FUZZ_TARGET({
  const bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  charmix::readGltfCharacter(charmix::fuzz::writeInput(glb ? "in.glb" : "in.gltf", data, size), true);
})
