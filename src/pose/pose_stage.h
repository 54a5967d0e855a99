/// @file pose_stage.h
/// @brief The pose stage: the unified skeleton's pose at one frame, from a clip of the
/// source, of the target, or made on the exported unified rig, transferred to both
/// characters (paper §6).
#pragma once

#include <string>

#include "io/pose_json.h"

namespace charmix {

struct PoseSettings {
  std::string unifiedPath;
  /// "" (rest pose), "source:NAME", "source:#N", "target:NAME", "target:#N", or
  /// "rig:FILE.glb[:NAME|:#N]" for a clip animated on the exported unified rig.
  std::string clip;
  int frame = 0;
  double fps = 30;
  bool loop = true;  ///< wrap past the clip's end; false: a frame past it is refused
  bool keepRootMotion = true;
  std::string outputPath;
  bool force = false;
};

/// Computes the pose (nothing written). @throws InputError, ConfigError.
PoseFile computePose(const PoseSettings& settings);

/// Runs the stage: computePose() and an atomic write.
PoseFile runPose(const PoseSettings& settings);

}  // namespace charmix
