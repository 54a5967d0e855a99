/// @file part_names.h
/// @brief The bone name of each part label a rendered mesh carries, from the file that
/// defines its skeleton: `unified.json` (a blended frame's labels are unified bone
/// indices) or a character's `rig.json` (its segmented rest mesh).
#pragma once

#include <string>
#include <vector>

namespace charmix {

/// Bone names by index. @throws InputError naming the file and the field when it is
/// neither a charmix.unified/1 nor a charmix.rig/1 file.
std::vector<std::string> readPartNames(const std::string& path);

}  // namespace charmix
