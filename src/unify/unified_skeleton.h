/// @file unified_skeleton.h
/// @brief Building the unified skeleton at step t (paper §5, supplement Algorithm 2): constrained
/// bones from 1-to-1 pairs, loose bones from 1-to-many pairs (the single bone split in
/// proportion to the chain's lengths), virtual bones from 1-to-void pairs. Its topology
/// (names, parents, types, order) depends only on the correspondence, never on t.
#pragma once

#include <string>
#include <vector>

#include "core/skeleton.h"
#include "core/unified_skeleton.h"

namespace charmix {

struct Correspondence;
struct RigFile;

/// Builds the unified skeleton. Pairs must cover both skeletons (checkCovers).
/// @throws InputError naming `correspondenceFile` for pairs the hierarchy cannot place.
UnifiedSkeleton buildUnifiedSkeleton(const Correspondence& corr, const RigFile& source,
                                     const RigFile& target, double t,
                                     const std::string& correspondenceFile);

/// A character's bone box used for mapping: the part's vertex box, reaching back along y
/// to the bone's head; parts without geometry (hasPartGeometry) become a thin box about
/// the bone axis, and every extent is at least 1e-3 of the rest height (bounding-box
/// mapping divides by it).
Box mappingBox(const Bone& bone, double restHeight);

}  // namespace charmix
