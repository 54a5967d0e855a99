/// @file unified_json.h
/// @brief `unified.json` (format "charmix.unified/1"): the unify stage's unified skeleton
/// at one t, with the files it came from, read by the pose and blend stages.
#pragma once

#include <string>

#include "core/unified_skeleton.h"

namespace charmix {

inline constexpr const char* kUnifiedFormat = "charmix.unified/1";

struct UnifiedFile {
  /// rig.json and correspondence paths, usable from the working folder (stored relative
  /// to unified.json's folder).
  std::string sourceRig, targetRig;
  std::string sourceName, targetName;
  std::string correspondence;
  std::vector<std::string> sourceBones, targetBones;  ///< names, by bone index
  UnifiedSkeleton skeleton;
};

/// Writes atomically. @throws IoError.
void writeUnifiedJson(const std::string& path, const UnifiedFile& file);

/// @throws InputError naming the file and key path.
UnifiedFile readUnifiedJson(const std::string& path);

}  // namespace charmix
