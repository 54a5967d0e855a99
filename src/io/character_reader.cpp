#include "io/character_reader.h"

#include <algorithm>
#include <filesystem>

#include "core/base_colour.h"
#include "core/errors.h"
#include "core/rig_builder.h"
#include "io/gltf_reader.h"
#include "io/rignet_reader.h"

namespace charmix {

Character loadCharacter(const std::string& path, bool colours) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  Character ch;
  if (ext == ".glb" || ext == ".gltf") {
    ch = readGltfCharacter(path, colours);
  } else if (ext == ".obj") {
    ch = readRignetCharacter(path);
  } else {
    throw UnsupportedError(path, "", "unknown character format '" + ext +
                                         "' (expected .glb, .gltf or RigNet .obj)");
  }
  completeRig(ch);
  // A format without colour (RigNet) is white, the glTF default material's colour.
  if (colours && ch.mesh.baseColours.empty()) computeVertexBaseColours(ch);
  return ch;
}

}  // namespace charmix
