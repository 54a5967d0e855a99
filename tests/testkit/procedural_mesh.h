/// @file procedural_mesh.h
/// @brief Meshes and one-bone characters with exact answers, written as charmix stage
/// files (rig.json + rest.ply) without going through glTF.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/math.h"

namespace charmix::testing {

/// An icosphere of radius r about c, subdivided `levels` times (appended).
void icosphere(Vec3 c, double r, int levels, std::vector<Vec3>* pos,
               std::vector<std::array<int, 3>>* tris);

/// An axis-aligned box mesh from lo to hi (appended), outward-facing.
void boxMesh(Vec3 lo, Vec3 hi, std::vector<Vec3>* pos, std::vector<std::array<int, 3>>* tris);

/// One rigid part per bone: `parts[i]` is bone i's mesh; `parents[i]` its parent (-1 root),
/// `heads[i]` its head. Writes `dir`/rig.json and `dir`/rest.ply (completeRig rules).
struct PartSpec {
  std::string name;
  int parent = -1;
  Vec3 head;
  std::vector<Vec3> positions;
  std::vector<std::array<int, 3>> triangles;
};
void writeRigidCharacter(const std::string& dir, const std::string& name,
                         const std::vector<PartSpec>& parts);

}  // namespace charmix::testing
