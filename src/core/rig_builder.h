/// @file rig_builder.h
/// @brief Completes a loaded character's rig: per-vertex part labels (paper §4), bone
/// levels, tails (DESIGN.md rule), lengths, damped-track frames and bone-local part boxes.
#pragma once

#include "core/character.h"

namespace charmix {

/// Rest height: the Y extent of the rest mesh, world units (what a glTF viewer shows).
double restHeight(const RestMesh& mesh);

/// Fills mesh.labels and, for every bone, level, tail, length, frame, part and
/// partVertices. Heads, parents and children must already be set; parents precede
/// children in `skeleton.bones`.
///
/// Tails: a single child's head; with several children, the child that continues the
/// incoming direction (within ~25 degrees), else the children's mean, else the child with
/// the largest subtree; a leaf extends along its parent's y axis to the far end of its
/// part (toward the part's centroid instead when that lies over 60 degrees off the
/// parent's axis), or half its parent's length (5% of the rest height for a lone root)
/// when it has no part.
/// Frames: y along head to tail; x/z carried from the parent's frame by the smallest
/// rotation (Blender's damped track; roots start from world axes). Zero-length bones take
/// their parent's frame.
void completeRig(Character& character);

}  // namespace charmix
