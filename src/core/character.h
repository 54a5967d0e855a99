/// @file character.h
/// @brief A rigged character in rest pose: node graph, skeleton, skinned mesh and clips,
/// independent of the file format it came from.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/math.h"
#include "core/skeleton.h"
#include "core/texture.h"

namespace charmix {

/// One node of the source scene graph (glTF), kept so clips can be sampled through
/// animated non-joint ancestors.
struct SceneNode {
  std::string name;
  int parent = -1;
  bool hasMatrix = false;  ///< glTF `matrix` given (such nodes are not animated)
  Mat4 matrix;             ///< local matrix when hasMatrix
  Trs trs;                 ///< local TRS otherwise
  int bone = -1;           ///< index of the bone this node is, or -1
};

/// Up to kMaxInfluences (bone, weight) pairs per vertex; weights sum to 1, unused slots
/// have weight 0 and bone -1.
constexpr int kMaxInfluences = 8;
struct SkinInfluences {
  std::array<int, kMaxInfluences> bone;
  std::array<float, kMaxInfluences> weight;
  /// Where this influence alone puts the vertex at rest (its bind position through the
  /// joint's rest skinning matrix), world units. Equal to the rest position for every
  /// influence when the bind pose is the rest pose; kept apart so posing skins from the
  /// bind pose exactly as glTF does, whatever the file's default transforms.
  std::array<Vec3, kMaxInfluences> rest;
  SkinInfluences() {
    bone.fill(-1);
    weight.fill(0.f);
  }
};

/// The rest-pose triangle mesh in world space, all primitives merged.
struct RestMesh {
  std::vector<Vec3> positions;                ///< #V, world units
  std::vector<std::array<int, 3>> triangles;  ///< #F, indices into positions
  std::vector<SkinInfluences> influences;     ///< #V
  std::vector<int> labels;                    ///< #V: bone of max weight (paper §4)
  /// Base colour (core/base_colour.h), filled only when a reader is asked for colours;
  /// all four are then #V.
  std::vector<int> materials;                    ///< index into Character::materials, -1 none
  std::vector<std::array<float, 2>> texcoords;   ///< TEXCOORD_n of the material's texture
  std::vector<Vec3> vertexColours;               ///< COLOR_0, linear RGB (1 where absent)
  std::vector<Vec3> baseColours;                 ///< the three multiplied at the vertex, linear
};

/// A material as far as its base colour goes (glTF pbrMetallicRoughness, or
/// KHR_materials_unlit, whose colour is the same base colour).
struct BaseColourMaterial {
  std::string name;
  Vec3 factor{1, 1, 1};  ///< baseColorFactor, linear RGB
  int texture = -1;      ///< index into Character::textures; -1 none (or unreadable)
  int texCoord = 0;      ///< which TEXCOORD_n the texture reads
  bool unlit = false;    ///< KHR_materials_unlit
};

enum class ChannelPath { Translation, Rotation, Scale };
enum class Interpolation { Linear, Step, CubicSpline };

/// One animation channel: keyframes for one node property.
struct Channel {
  int node = -1;
  ChannelPath path = ChannelPath::Translation;
  Interpolation interpolation = Interpolation::Linear;
  std::vector<float> times;  ///< seconds, increasing
  /// Components per key: 3 (T, S) or 4 (R, xyzw); CUBICSPLINE stores in-tangent, value,
  /// out-tangent for every key, as glTF does.
  std::vector<float> values;
};

struct Clip {
  std::string name;  ///< may be empty (CesiumMan's walk): refer to clips by index too
  int index = 0;
  double start = 0;     ///< earliest key time, seconds
  double duration = 0;  ///< latest minus earliest key time, seconds
  std::vector<Channel> channels;
};

struct SourceInfo {
  std::string file;    ///< path as given
  std::string format;  ///< "gltf", "glb" or "rignet"
  std::string sha256;  ///< of the main file
  std::vector<std::string> sideFiles;  ///< external buffers, hashed into `sha256` in order
};

struct Character {
  std::string name;
  SourceInfo source;
  std::vector<SceneNode> nodes;  ///< empty for RigNet input
  Skeleton skeleton;
  RestMesh mesh;
  std::vector<Clip> clips;
  int rigidMeshes = 0;  ///< unskinned meshes attached to a joint
  int skins = 0;
  /// Base colour sources (read only when asked for colours).
  std::vector<BaseColourMaterial> materials;
  std::vector<Texture> textures;
  /// One line each: what was read with less than the file asks (an image that is missing
  /// or cannot be decoded, a texture extension charmix does not read).
  std::vector<std::string> warnings;
};

}  // namespace charmix
