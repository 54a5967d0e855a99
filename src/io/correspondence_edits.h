/// @file correspondence_edits.h
/// @brief User edits to a correspondence (paper Fig. 5), format
/// "charmix.correspondence-edits/1": pairs forced by bone name before the rest is solved.
///
/// ```json
/// {"format": "charmix.correspondence-edits/1",
///  "pairs": [{"source": "b_Head_05", "target": "head"},
///            {"source": "b_Tail01_012", "target": null}]}
/// ```
/// `null` (or `[]`) on one side forces the other bone to void.
#pragma once

#include <string>
#include <vector>

namespace charmix {

inline constexpr const char* kCorrespondenceEditsFormat = "charmix.correspondence-edits/1";

struct CorrespondenceEdit {
  std::string source, target;  ///< bone names; one may be empty (forced void)
  std::string field;           ///< key path in the file ("pairs[2]"), for messages
};

struct CorrespondenceEdits {
  std::string file;
  std::vector<CorrespondenceEdit> pairs;
};

/// Reads the file's syntax (names are checked against the skeletons by the stage).
/// @throws InputError naming the file and key path.
CorrespondenceEdits readCorrespondenceEdits(const std::string& path);

/// The file's text for `edits` (forced voids as `null`), as readCorrespondenceEdits reads it.
std::string correspondenceEditsText(const CorrespondenceEdits& edits);

/// Writes `edits` to `path` atomically. @throws IoError.
void writeCorrespondenceEdits(const std::string& path, const CorrespondenceEdits& edits);

}  // namespace charmix
