/// @file character_reader.h
/// @brief Loads a character by file type (.glb, .gltf, RigNet .obj) and completes its rig.
#pragma once

#include <string>

#include "core/character.h"

namespace charmix {

/// Reads `path` and runs completeRig(): the character every stage starts from.
/// @throws InputError (bad file) or UnsupportedError (unknown extension or feature).
Character loadCharacter(const std::string& path);

}  // namespace charmix
