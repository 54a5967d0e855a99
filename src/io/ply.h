/// @file ply.h
/// @brief Triangle meshes as binary little-endian PLY: positions (float x y z), optional
/// per-vertex colour (uchar red green blue) and bone label (int bone), triangles.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/math.h"

namespace charmix {

struct PlyMesh {
  std::vector<Vec3> positions;                ///< #V
  std::vector<std::array<int, 3>> triangles;  ///< #F
  std::vector<std::array<unsigned char, 3>> colors;  ///< #V or empty
  std::vector<int> labels;                    ///< #V or empty (bone index per vertex)
};

/// Marker written into every charmix PLY header (used to allow replacing our own files).
inline constexpr const char* kPlyMarker = "comment charmix";

/// Writes atomically. @throws IoError.
void writePly(const std::string& path, const PlyMesh& mesh, const std::string& comment);

/// Reads a binary little-endian or ASCII PLY with float/double x y z and a triangle (or
/// polygon, fanned) face list. @throws InputError naming the file and the element.
PlyMesh readPly(const std::string& path);

}  // namespace charmix
