/// @file character_reader.h
/// @brief Loads a character by file type (.glb, .gltf, RigNet .obj) and completes its rig.
#pragma once

#include <string>

#include "core/character.h"

namespace charmix {

/// Reads `path` and runs completeRig(): the character every stage starts from.
/// @throws InputError (bad file) or UnsupportedError (unknown extension or feature).
/// @param colours also read the base colour (glTF only; see readGltfCharacter).
Character loadCharacter(const std::string& path, bool colours = false);

}  // namespace charmix
