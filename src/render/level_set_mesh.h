/// @file level_set_mesh.h
/// @brief Level-set `.vdb` files as render meshes: the zero crossing of the grid named
/// `surface` (or of the first level-set grid) through openvdb::tools::volumeToMesh.
#pragma once

#include <string>

#include "render/render_mesh.h"

namespace charmix {

/// Meshes the level set in `path` (world units as the grid's transform gives them;
/// quads are split into triangles, wound counter-clockwise seen from outside, where the
/// level set is positive). Normals are not computed. When the file also holds an Int32
/// grid named `partid` (part / unified-bone index per voxel, background -1), each vertex
/// takes the label of its nearest voxel, so the `parts` material works on blended frames;
/// otherwise labels stay empty. A Vec3f grid named `albedo` (the blend's colour grid,
/// linear RGB) gives each vertex its colour, read trilinearly, for the `albedo` material.
/// @throws InputError naming the file and the grid when the file cannot be read, holds no
/// float level set, or its surface is empty.
RenderMesh meshLevelSet(const std::string& path);

}  // namespace charmix
