/// @file edit_constraints.h
/// @brief Turns user edits (bone names) into recursion constraints (bone indices),
/// refusing edits the hierarchy cannot honour.
#pragma once

#include "core/skeleton.h"
#include "correspond/hierarchy_match.h"
#include "io/correspondence_edits.h"

namespace charmix {

/// @throws InputError naming the edits file, the pair's key path and the bone when a
/// name is unknown, a bone is used twice, or two forced pairs disagree on ancestry
/// (s1 above s2 but d1 not above d2, or the reverse).
MatchConstraints resolveEdits(const CorrespondenceEdits& edits, const Skeleton& source,
                              const Skeleton& target);

}  // namespace charmix
