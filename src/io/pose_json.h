/// @file pose_json.h
/// @brief `pose.json` (format "charmix.pose/1"): one frame's pose of the unified skeleton
/// and its transfer to the source and target: per bone the local delta and the posed
/// bone-local -> world matrix (column-major, 16 numbers).
#pragma once

#include <string>
#include <vector>

#include "core/math.h"

namespace charmix {

inline constexpr const char* kPoseFormat = "charmix.pose/1";

struct PoseSide {
  std::vector<std::string> bones;
  std::vector<Mat4> deltas, world;
};

struct PoseFile {
  std::string unified;  ///< unified.json path as given
  std::string clip;     ///< clip spec, or "rest"
  int frame = 0;
  double fps = 30, time = 0;  ///< seconds into the clip (after looping)
  double t = 0;               ///< the unified skeleton's t
  PoseSide unifiedSide, source, target;
};

void writePoseJson(const std::string& path, const PoseFile& pose);
PoseFile readPoseJson(const std::string& path);

}  // namespace charmix
