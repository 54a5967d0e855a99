#include "eval/silhouette.h"

#include <algorithm>

#include "core/errors.h"

namespace charmix {

SilhouetteOverlap silhouetteOverlap(const ExrFrame& a, const ExrFrame& b, double threshold,
                                    const std::string& fileB) {
  if (a.width != b.width)
    throw InputError(fileB, "width",
                     std::to_string(b.width) + " differs from " + std::to_string(a.width));
  if (a.height != b.height)
    throw InputError(fileB, "height",
                     std::to_string(b.height) + " differs from " + std::to_string(a.height));
  SilhouetteOverlap o;
  double lo = 0, hi = 0;
  const size_t n = static_cast<size_t>(a.width) * a.height;
  for (size_t i = 0; i < n; ++i) {
    const double x = std::clamp<double>(a.rgba[4 * i + 3], 0, 1),
                 y = std::clamp<double>(b.rgba[4 * i + 3], 0, 1);
    const bool inA = x > threshold, inB = y > threshold;
    o.pixelsA += inA;
    o.pixelsB += inB;
    o.intersection += inA && inB;
    o.unions += inA || inB;
    lo += std::min(x, y);
    hi += std::max(x, y);
  }
  o.iou = o.unions ? double(o.intersection) / double(o.unions) : 1.0;
  o.softIou = hi > 0 ? lo / hi : 1.0;
  return o;
}

}  // namespace charmix
