/// @file part_mesh.h
/// @brief Cuts the labelled rest mesh into per-bone surface patches and closes each into a
/// solid: vertices welded by position, every boundary loop capped with a fan from its
/// centroid (the patches are open where neighbouring parts meet, and game meshes have holes).
#pragma once

#include <array>
#include <vector>

#include "core/math.h"

namespace charmix {

struct PartMesh {
  std::vector<Vec3> positions;                ///< welded, world units
  std::vector<std::array<int, 3>> triangles;  ///< patch triangles, then cap triangles
  int patchTriangles = 0;                     ///< leading triangles that are the patch
  int boundaryLoops = 0;                      ///< loops capped
};

/// Patches for bones 0..boneCount-1. A triangle goes to every bone that labels one of its
/// vertices, so neighbouring patches overlap by a triangle row and leave no crack.
/// @param weldTolerance positions closer than this (world units) are one vertex
std::vector<PartMesh> buildPartMeshes(const std::vector<Vec3>& positions,
                                      const std::vector<std::array<int, 3>>& triangles,
                                      const std::vector<int>& labels, int boneCount,
                                      double weldTolerance);

}  // namespace charmix
