/// @file rig_json.h
/// @brief `rig.json` (format "charmix.rig/1"), the segment stage's output and every later
/// stage's view of a character: bones with rest heads, tails, frames and bone-local part
/// boxes, per-vertex part labels, clips, the rest mesh file and the source's hash.
#pragma once

#include <string>
#include <vector>

#include "core/character.h"

namespace charmix {

inline constexpr const char* kRigFormat = "charmix.rig/1";

struct ClipInfo {
  int index = 0;
  std::string name;
  double start = 0, duration = 0;  ///< seconds
  int channels = 0;
};

struct RigFile {
  std::string name;
  SourceInfo source;
  Skeleton skeleton;
  std::vector<int> labels;  ///< bone index per rest-mesh vertex
  std::string meshFile;     ///< as stored: relative to the rig.json folder
  int meshVertices = 0, meshTriangles = 0;
  /// What the mesh file's vertex colours are: "base" (the base colour, 8-bit sRGB) or
  /// "parts" (part colours; files written before colours were read say nothing).
  std::string meshColours = "parts";
  double height = 0;  ///< rest height (Y extent), world units
  Box bounds;         ///< rest-mesh box, world
  std::vector<ClipInfo> clips;
  int skins = 0, rigidMeshes = 0;
};

/// The rig file describing a completed character whose mesh is stored as `meshFile`.
RigFile makeRigFile(const Character& character, const std::string& meshFile);

/// Writes atomically. @throws IoError.
void writeRigJson(const std::string& path, const RigFile& rig);

/// Reads and validates every field. @throws InputError naming the file and key path.
RigFile readRigJson(const std::string& path);

/// Path of the rig's mesh file, resolved against the folder of `rigPath`.
std::string rigMeshPath(const std::string& rigPath, const RigFile& rig);

}  // namespace charmix
