/// @file rignet_reader.h
/// @brief Reads RigNet's dataset format (the paper's): a mesh `NAME.obj` beside
/// `NAME_rig.txt` with `joints NAME x y z`, `root NAME`, `skin V (JOINT W)+` and
/// `hier PARENT CHILD` lines. Vertices in `skin` lines are 0-based.
#pragma once

#include <string>

#include "core/character.h"

namespace charmix {

/// The rig file that goes with `objPath` (`X.obj` -> `X_rig.txt`).
std::string rignetRigPath(const std::string& objPath);

/// Loads the mesh and its rig; the rest pose is the mesh as stored. Same contract as
/// readGltfCharacter (heads, parents, influences; completeRig() does the rest).
/// @throws InputError naming the file and line.
Character readRignetCharacter(const std::string& objPath);

}  // namespace charmix
