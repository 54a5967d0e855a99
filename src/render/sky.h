/// @file sky.h
/// @brief Radiance arriving from the dome over the scene: a zenith-to-horizon gradient, or
/// a lat-long HDR environment image (OpenEXR, or Radiance RGBE read here).
#pragma once

#include <string>
#include <vector>

#include "core/math.h"
#include "render/render_options.h"

namespace charmix {

class Sky {
 public:
  /// Loads `lighting.environment` when set. @throws InputError naming the image.
  explicit Sky(const Lighting& lighting);
  /// Linear RGB radiance from unit world direction `dir` (already scaled by skyIntensity).
  Vec3 radiance(Vec3 dir) const;

 private:
  Lighting light_;
  int envWidth_ = 0, envHeight_ = 0;
  std::vector<float> env_;  ///< envWidth * envHeight * 3, rows from +Y (top) down
};

}  // namespace charmix
