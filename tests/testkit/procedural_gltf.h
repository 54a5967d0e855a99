/// @file procedural_gltf.h
/// @brief Tiny rigged characters built in code and written as real glTF files, whose
/// correct tails, frames and labels are known by construction.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/math.h"

namespace charmix::testing {

struct ProcJoint {
  std::string name;
  int parent = -1;   ///< index into ProcCharacter::joints, -1 for a root
  Trs local;         ///< rest local transform relative to the parent joint (or the root node)
  bool writeAsMatrix = false;
};

/// A box of geometry for one part: vertices given in world rest space.
struct ProcPart {
  Vec3 from, to;     ///< segment the box surrounds
  double radius = 0.1;
  int joint = 0;     ///< fully weighted to this joint
  int skin = 0;      ///< which skin the primitive uses; -1: rigid mesh parented to `joint`
};

struct ProcKey {
  float time;
  std::vector<float> value;  ///< 3 or 4 components (times 3 for CUBICSPLINE)
};

struct ProcChannel {
  int joint;
  std::string path;           ///< "translation", "rotation", "scale"
  std::string interpolation;  ///< "LINEAR", "STEP", "CUBICSPLINE"
  std::vector<ProcKey> keys;
};

struct ProcCharacter {
  std::vector<ProcJoint> joints;
  std::vector<ProcPart> parts;
  std::vector<ProcChannel> channels;  ///< one animation "Clip0" if non-empty
  int skins = 1;                      ///< skins all list every joint
  /// Transform of a non-joint root node above all joints (e.g. a Z-up fix).
  Trs rootNode;
  /// The skinned mesh's own space relative to world (as CesiumMan's Z-up); IBMs include it.
  Mat4 meshSpace;
};

/// Writes `c` as a .gltf with an embedded base64 buffer, or a side .bin when
/// `embedBuffers` is false.
void writeProceduralGltf(const ProcCharacter& c, const std::string& path,
                         bool embedBuffers = true);

/// A three-joint chain up +Y: heads at y = 0, 1, 2; parts y 0-1, 1-2, 2-2.6.
ProcCharacter threeJointChain();

/// root(0,0,0) -> chest(0,1,0) -> {neck(0,1.5,0) -> neck_end(0,1.8,0, no geometry),
/// armL(0.5,1,0) -> handL(1,1,0), armR(-0.5,1,0)}.
ProcCharacter branchingBiped();

}  // namespace charmix::testing
