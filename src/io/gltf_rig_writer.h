/// @file gltf_rig_writer.h
/// @brief Writes a skeleton with a skinned proxy mesh as a binary glTF (.glb) that DCCs
/// import as an armature (the unified rig animators pose, paper Fig. 9).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/math.h"

namespace charmix {

struct RigExport {
  struct Joint {
    std::string name;
    int parent = -1;  ///< earlier joint, or -1
    Mat4 world;       ///< rest joint -> world (rotation and translation only)
  };
  std::vector<Joint> joints;
  std::vector<Vec3> positions;               ///< proxy mesh, world rest space
  std::vector<int> vertexJoint;              ///< rigidly bound joint per vertex
  std::vector<std::array<int, 3>> triangles;
  std::string meshName = "proxy";
};

/// Writes atomically. @throws IoError.
void writeRigGlb(const std::string& path, const RigExport& rig);

}  // namespace charmix
