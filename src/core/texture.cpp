#include "core/texture.h"

#include <algorithm>
#include <cmath>

namespace charmix {

double srgbToLinear(double c) {
  c = std::clamp(c, 0.0, 1.0);
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

double linearToSrgb(double c) {
  c = std::clamp(c, 0.0, 1.0);
  return c <= 0.0031308 ? c * 12.92 : 1.055 * std::pow(c, 1 / 2.4) - 0.055;
}

std::array<uint8_t, 3> linearToSrgb8(Vec3 c) {
  std::array<uint8_t, 3> out;
  for (int a = 0; a < 3; ++a) {
    const double v = std::isfinite(c[a]) ? c[a] : 0.0;
    out[a] = static_cast<uint8_t>(std::lround(linearToSrgb(v) * 255));
  }
  return out;
}

Vec3 srgb8ToLinear(const std::array<uint8_t, 3>& c) {
  return {srgbToLinear(c[0] / 255.0), srgbToLinear(c[1] / 255.0), srgbToLinear(c[2] / 255.0)};
}

namespace {

/// Texel index `i` of an axis of `n` texels, wrapped.
int wrapIndex(long long i, int n, TextureWrap mode) {
  switch (mode) {
    case TextureWrap::ClampToEdge:
      return static_cast<int>(std::clamp<long long>(i, 0, n - 1));
    case TextureWrap::MirroredRepeat: {
      const long long period = 2LL * n;
      long long m = i % period;
      if (m < 0) m += period;
      return static_cast<int>(m < n ? m : period - 1 - m);
    }
    case TextureWrap::Repeat:
    default: {
      long long m = i % n;
      return static_cast<int>(m < 0 ? m + n : m);
    }
  }
}

/// Floor of a coordinate in texels, kept in range for any finite input (a texture
/// coordinate of 1e30 is legal glTF).
long long texelFloor(double x) {
  constexpr double kLimit = 4.0e15;
  return static_cast<long long>(std::floor(std::clamp(x, -kLimit, kLimit)));
}

}  // namespace

Vec3 sampleTexture(const Texture& t, double u, double v) {
  if (t.width <= 0 || t.height <= 0 || t.texels.size() < size_t(t.width) * t.height * 3)
    return {1, 1, 1};
  if (!std::isfinite(u)) u = 0;
  if (!std::isfinite(v)) v = 0;
  auto texel = [&](int i, int j) {
    const float* p = &t.texels[(size_t(j) * t.width + i) * 3];
    return Vec3{p[0], p[1], p[2]};
  };
  const double x = u * t.width, y = v * t.height;
  if (t.nearest)
    return texel(wrapIndex(texelFloor(x), t.width, t.wrapS), wrapIndex(texelFloor(y), t.height, t.wrapT));
  const long long x0 = texelFloor(x - 0.5), y0 = texelFloor(y - 0.5);
  const double fx = (x - 0.5) - double(x0), fy = (y - 0.5) - double(y0);
  const int i0 = wrapIndex(x0, t.width, t.wrapS), i1 = wrapIndex(x0 + 1, t.width, t.wrapS);
  const int j0 = wrapIndex(y0, t.height, t.wrapT), j1 = wrapIndex(y0 + 1, t.height, t.wrapT);
  return (texel(i0, j0) * (1 - fx) + texel(i1, j0) * fx) * (1 - fy) +
         (texel(i0, j1) * (1 - fx) + texel(i1, j1) * fx) * fy;
}

}  // namespace charmix
