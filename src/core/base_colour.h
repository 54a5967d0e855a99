/// @file base_colour.h
/// @brief A character's base colour anywhere on its rest surface: baseColorFactor x
/// baseColorTexture (at the interpolated texture coordinate) x COLOR_0 (interpolated),
/// in linear light, as a glTF viewer shows an unlit surface.
#pragma once

#include <array>

#include "core/character.h"
#include "core/math.h"

namespace charmix {

/// Whether the mesh carries colour (a reader filled its colour arrays).
bool hasBaseColour(const RestMesh& mesh);

/// Base colour at barycentric weights `w` (summing to 1) of triangle `tri` of the rest
/// mesh; the triangle's material is its first vertex's (glTF vertices belong to one
/// primitive). White when the mesh carries no colour.
Vec3 surfaceBaseColour(const Character& character, const std::array<int, 3>& tri, Vec3 w);

/// Fills mesh.baseColours from the other colour arrays, vertex by vertex.
void computeVertexBaseColours(Character& character);

/// Barycentric weights of the point of triangle abc nearest to q (Voronoi regions of
/// vertices, edges and face, as pointTriangleDistance2 finds it).
Vec3 closestBarycentric(Vec3 q, Vec3 a, Vec3 b, Vec3 c);

}  // namespace charmix
