#include "core/palette.h"

#include <cmath>

namespace charmix {

std::array<uint8_t, 3> partColor(int index) {
  if (index < 0) return {128, 128, 128};
  double h = std::fmod(0.11 + index * 0.618033988749895, 1.0) * 6.0;
  double s = (index % 3 == 2) ? 0.45 : 0.7, v = (index % 2) ? 0.8 : 0.95;
  int i = static_cast<int>(h);
  double f = h - i, p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double r, g, b;
  switch (i % 6) {
    case 0: r = v, g = t, b = p; break;
    case 1: r = q, g = v, b = p; break;
    case 2: r = p, g = v, b = t; break;
    case 3: r = p, g = q, b = v; break;
    case 4: r = t, g = p, b = v; break;
    default: r = v, g = p, b = q; break;
  }
  return {uint8_t(std::lround(r * 255)), uint8_t(std::lround(g * 255)), uint8_t(std::lround(b * 255))};
}

}  // namespace charmix
