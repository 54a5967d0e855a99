/// @file clip_sampler.h
/// @brief Samples animation clips (translation, rotation, scale; LINEAR, STEP,
/// CUBICSPLINE) into node and bone transforms.
#pragma once

#include <string>
#include <vector>

#include "core/character.h"

namespace charmix {

/// Local TRS of every scene node at `time` seconds (clamped to the channel's keys); nodes
/// a clip does not animate keep their rest TRS. Size = character.nodes.size().
std::vector<Trs> sampleClip(const Character& character, const Clip& clip, double time);

/// World matrices of every node for the given local TRS (see sampleClip). Nodes with a
/// glTF `matrix` and no animated property keep that matrix.
std::vector<Mat4> nodeWorldMatrices(const Character& character, const std::vector<Trs>& local,
                                    const Clip* clip);

/// Per-bone world matrices at `time` (index = bone).
std::vector<Mat4> boneWorldMatrices(const Character& character, const Clip& clip, double time);

/// Per-bone local transforms at `time`: relative to the parent bone's world matrix (through
/// any non-joint nodes between them), or world for roots. Index = bone.
std::vector<Mat4> boneLocalMatrices(const Character& character, const Clip& clip, double time);

/// The clip named by `spec` ("NAME" or "#N") in `character`.
/// @throws InputError naming `file` and listing the clips when there is none such.
const Clip& findCharacterClip(const Character& character, const std::string& spec,
                              const std::string& file);

/// The clip time of `frame` at `fps`: start + frame / fps, wrapped by the duration when
/// `loop`. Seconds. Without `loop` the frame must lie within the clip (to a hundredth of
/// a frame): a frame past its end is a mistake in the shot, not a pose to invent.
/// @throws InputError naming `file` and the clip (`animations[N]`) for a frame past the end
double characterClipTime(const Clip& clip, double frame, double fps, bool loop,
                         const std::string& file);

}  // namespace charmix
