/// @file gltf_reader.h
/// @brief Reads a rigged glTF 2.0 character (.glb, or .gltf with embedded or side buffers)
/// into its rest pose: every skinned primitive of every mesh node skinned with the nodes'
/// default transforms, all skins merged into one skeleton over the union of their joints,
/// rigid meshes under a joint attached to it, and every clip's channels.
#pragma once

#include <string>

#include "core/character.h"

namespace charmix {

/// Loads `path`. The returned character has bone names, parents, nodes and heads set, and
/// mesh positions (world, rest pose), triangles and normalised influences; tails, frames,
/// labels and part boxes are filled by completeRig() (core/rig_builder.h).
/// @throws InputError naming the file and the glTF field on any malformed or unsupported
/// content (no skin, accessors out of bounds, non-finite values, node cycles, ...).
/// @param colours also read the base colour (materials, decoded base-colour textures,
/// TEXCOORD_n, COLOR_0; core/base_colour.h). What of it cannot be read leaves the factor
/// colour and a line in Character::warnings, never an error.
Character readGltfCharacter(const std::string& path, bool colours = false);

}  // namespace charmix
