/// @file correspond.h
/// @brief The correspond stage: two `rig.json` files (+ optional user edits) in,
/// `correspondence.json` (and optionally the correspondence picture) out.
#pragma once

#include <string>

#include "correspond/bone_costs.h"
#include "correspond/skeleton_correspondence.h"
#include "io/correspondence_edits.h"
#include "io/correspondence_json.h"
#include "io/rig_json.h"

namespace charmix {

struct CorrespondSettings {
  std::string sourceRig, targetRig;  ///< rig.json paths (t = 0 and t = 1)
  std::string output;                ///< correspondence.json path
  std::string edits;                 ///< optional edits file ("" for none)
  std::string image;                 ///< optional PNG path ("" for none)
  /// Optional edits file to write with the pairs that would keep the lost limbs (see
  /// CorrespondResult::lostLimbs); "" for none. Never replaces a file without `force`.
  std::string suggestEdits;
  int imageSize = 512;               ///< pixels per character panel
  bool force = false;                ///< replace files charmix did not write
  CostSettings costs;
};

struct CorrespondResult {
  Correspondence correspondence;
  SkeletonCorrespondence match;
  /// Limbs both characters lose where they could pair (correspond/lost_limbs.h), as
  /// edits by bone name that would pair them: each vanishes from the in-between on both
  /// sides unless forced.
  CorrespondenceEdits lostLimbs;
};

/// Names the pairs of `match` with the rigs' bone names, in DESIGN.md's format.
Correspondence toCorrespondence(const SkeletonCorrespondence& match, const RigFile& source,
                                const std::string& sourceFile, const RigFile& target,
                                const std::string& targetFile);

/// Runs the stage. All inputs are read and checked before anything is written; the image
/// and the suggested edits are written before correspondence.json. @throws InputError,
/// ConfigError, IoError.
CorrespondResult runCorrespond(const CorrespondSettings& settings);

}  // namespace charmix
