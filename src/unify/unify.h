/// @file unify.h
/// @brief The unify stage: correspondence + both rigs + t -> unified.json, optionally a
/// glTF of the unified skeleton with a box per bone for animators.
#pragma once

#include <string>

#include "io/unified_json.h"

namespace charmix {

struct UnifySettings {
  std::string correspondencePath;
  std::string sourceRig, targetRig;  ///< empty: the files the correspondence names
  double t = 0.5;
  std::string outputPath;            ///< unified.json; may be empty with exportRig
  std::string exportRig;             ///< .glb path or empty
  bool force = false;
};

/// Loads the inputs and builds the unified skeleton (nothing written).
UnifiedFile makeUnified(const UnifySettings& settings);

/// Runs the stage. @throws InputError, ConfigError, IoError.
UnifiedFile runUnify(const UnifySettings& settings);

}  // namespace charmix
