#include "render/sky.h"

#include <OpenImageIO/imageio.h>
#include <algorithm>
#include <cmath>

#include "core/errors.h"

namespace charmix {

Sky::Sky(const Lighting& lighting) : light_(lighting) {
  if (light_.environment.empty()) return;
  auto in = OIIO::ImageInput::open(light_.environment);
  if (!in) throw InputError(light_.environment, "environment", "cannot open: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width < 2 || spec.height < 1 || spec.nchannels < 3)
    throw InputError(light_.environment, "environment", "expected an RGB lat-long image");
  std::vector<float> pixels(size_t(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data()))
    throw InputError(light_.environment, "environment", "cannot read: " + in->geterror());
  envWidth_ = spec.width;
  envHeight_ = spec.height;
  env_.resize(size_t(envWidth_) * envHeight_ * 3);
  for (size_t i = 0; i < size_t(envWidth_) * envHeight_; ++i)
    for (int c = 0; c < 3; ++c) env_[i * 3 + c] = pixels[i * spec.nchannels + c];
}

Vec3 Sky::radiance(Vec3 d) const {
  if (env_.empty()) {
    // Smooth gradient, brightest at the horizon; below it the same horizon colour so a
    // scene without ground still gets fill light from underneath.
    double h = std::clamp(d.y, 0.0, 1.0);
    double w = std::sqrt(h);
    return (light_.skyHorizon * (1 - w) + light_.skyZenith * w) * light_.skyIntensity;
  }
  constexpr double kPi = 3.14159265358979323846;
  double phi = std::atan2(d.x, -d.z) + light_.environmentRotation * kPi / 180;
  double u = phi / (2 * kPi);
  u -= std::floor(u);
  double v = std::acos(std::clamp(d.y, -1.0, 1.0)) / kPi;
  int x = std::min(envWidth_ - 1, int(u * envWidth_));
  int y = std::min(envHeight_ - 1, int(v * envHeight_));
  const float* p = &env_[(size_t(y) * envWidth_ + x) * 3];
  return Vec3{p[0], p[1], p[2]} * light_.skyIntensity;
}

}  // namespace charmix
