/// @file silhouette.h
/// @brief Silhouette overlap of two rendered frames, from their alpha (coverage) channels.
#pragma once

#include <string>

#include "io/exr_file.h"

namespace charmix {

struct SilhouetteOverlap {
  long long pixelsA = 0, pixelsB = 0;  ///< pixels with alpha above the threshold
  long long intersection = 0, unions = 0;
  double iou = 0;      ///< intersection / union of the thresholded masks (1 when both empty)
  double softIou = 0;  ///< sum of min(alpha) / sum of max(alpha): anti-aliased edges count
};

/// Compares the alpha channels pixel by pixel (same camera assumed).
/// @param threshold coverage in (0, 1) above which a pixel counts as inside
/// @throws InputError naming `fileB` and its `width`/`height` when the sizes differ.
SilhouetteOverlap silhouetteOverlap(const ExrFrame& a, const ExrFrame& b, double threshold,
                                    const std::string& fileB);

}  // namespace charmix
