/// @file correspondence_json.h
/// @brief `correspondence.json` (format "charmix.correspondence/1", DESIGN.md): the one
/// reader and the one writer of the correspond stage's output. Bones are named by their
/// rig.json names; every bone of both skeletons is in exactly one pair.
#pragma once

#include <string>
#include <vector>

#include "core/skeleton.h"

namespace charmix {

inline constexpr const char* kCorrespondenceFormat = "charmix.correspondence/1";

struct CorrespondencePair {
  /// "one_to_one", "one_to_many" (one side one bone, the other a chain, top first) or
  /// "one_to_void" (one side empty).
  std::string kind;
  std::vector<std::string> source, target;  ///< bone names
  double cost = -1;                          ///< written only when >= 0
};

struct CorrespondenceSide {
  std::string name;  ///< character name
  /// The rig.json path, usable from the working folder; stored relative to the
  /// correspondence file's folder.
  std::string file;
  int bones = 0;
};

struct Correspondence {
  CorrespondenceSide source, target;
  std::vector<CorrespondencePair> pairs;
};

/// The kind implied by the two sides' sizes, or "" when no kind fits (both empty, or
/// several bones on both sides).
std::string pairKind(size_t sourceBones, size_t targetBones);

/// Writes atomically in human-editable layout. @throws IoError.
void writeCorrespondenceJson(const std::string& path, const Correspondence& c);

/// Reads and checks the format, each pair's kind against its sides, and that no bone
/// appears twice. @throws InputError naming the file and key path.
Correspondence readCorrespondenceJson(const std::string& path);

/// Checks that the pairs name exactly the bones of `source` and `target`, each once.
/// @throws InputError naming `file` and the offending pair or bone.
void checkCovers(const Correspondence& c, const Skeleton& source, const Skeleton& target,
                 const std::string& file);

}  // namespace charmix
