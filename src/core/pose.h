/// @file pose.h
/// @brief Poses as per-bone local deltas, and linear blend skinning.
///
/// A bone's rest transform T_rest = [frame | head] maps bone-local points to world. A pose
/// gives each bone a delta D in its own rest-local frame; posed transforms follow the
/// hierarchy: T_b = T_parent * (T_parent,rest^-1 * T_b,rest) * D_b, with T_parent = I and
/// the rest-local term T_b,rest for roots. The same delta on two characters bends their
/// corresponding joints the same way (paper §6: Rot_s = Rot_d = Rot_k), since both frames
/// follow one convention (y along the bone, damped-track x/z).
#pragma once

#include <vector>

#include "core/character.h"

namespace charmix {

/// [frame | head] per bone, bone-local -> world.
std::vector<Mat4> restTransforms(const Skeleton& skeleton);

/// Posed bone-local -> world transforms from per-bone deltas (size = bones).
std::vector<Mat4> posedTransforms(const Skeleton& skeleton, const std::vector<Mat4>& deltas);

/// The deltas that reproduce `clip` at `time` seconds on its own character: glTF joint
/// transforms carried into the bone frames (including animated scale and translation).
std::vector<Mat4> clipDeltas(const Character& character, const Clip& clip, double time);

/// Linear blend skinning of the rest mesh under posed bone transforms, from each
/// influence's own rest position (SkinInfluences::rest), as glTF skins from the bind pose.
std::vector<Vec3> skinMesh(const Character& character, const std::vector<Mat4>& posed);

/// Weighted average of rigid-ish transforms: rotations by normalised, sign-aligned
/// quaternion sum (exact for two, close for nearby rotations), translation and scale
/// arithmetically.
Mat4 averageTransforms(const std::vector<Mat4>& transforms);

/// `m` with its translation multiplied by `ratio`: a delta carried between two sizes of
/// one skeleton (a pose made at one unified height, used at another).
Mat4 scaledTranslation(Mat4 m, double ratio);

/// Identity deltas for `n` bones.
std::vector<Mat4> identityDeltas(size_t n);

}  // namespace charmix
