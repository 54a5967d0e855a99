/// @file skinned_reference.h
/// @brief A reference pose that does not go through the unified rig: a character skinned
/// by one of its own clips with plain glTF linear blend skinning, for charmix-eval to
/// compare a blended frame with (issue 28).
#pragma once

#include <string>
#include <vector>

#include "core/character.h"
#include "core/clip_sampler.h"
#include "eval/eval_surface.h"

namespace charmix {

struct SkinReferenceSettings {
  std::string character;  ///< .glb / .gltf
  std::string clip;       ///< "NAME" or "#INDEX"; "" the rest pose (no clip)
  double frame = 0;       ///< frame number, 0 or more (fractions allowed)
  double fps = 30;        ///< frames per second; charmix-pose's default
  bool loop = true;       ///< wrap past the clip's end (charmix-pose's default); false: a frame past it is refused
  /// Keep the roots' horizontal travel (charmix-pose's default, --root-motion keep); false
  /// removes it as --root-motion remove does: each root bone's subtree moved back so the
  /// root's head keeps its rest x and z.
  bool keepRootMotion = true;
};

struct SkinnedReference {
  EvalSurface surface;  ///< the skinned mesh, world units (glTF world, Y up)
  std::string clip;     ///< the clip's name ("#N" when unnamed), "rest" without one
  double time = 0;      ///< clip time sampled, seconds (the clip's own clock)
};


/// Plain glTF linear blend skinning of the character's rest mesh: vertex = Σ_i w_i ·
/// (J_i(τ) · J_i(rest)^-1) · rest_i, where J is the joint node's world matrix through the
/// glTF node hierarchy with every node the clip animates sampled at `time` seconds (the
/// rest TRS elsewhere), and rest_i the influence's own rest position
/// (SkinInfluences::rest). `clip` null: the rest pose. #V positions, world units.
std::vector<Vec3> skinCharacter(const Character& character, const Clip* clip, double time,
                                bool keepRootMotion = true);

/// Loads the character (loadCharacter) and skins it (skinCharacter) at the settings'
/// frame. @throws ConfigError (fps, frame), InputError (file, clip), UnsupportedError
/// (a clip asked of a character without a glTF node graph).
SkinnedReference skinReference(const SkinReferenceSettings& settings);

}  // namespace charmix
