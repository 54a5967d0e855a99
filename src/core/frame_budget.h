/// @file frame_budget.h
/// @brief Caps on a rendered frame and on a shot, checked before anything is allocated or
/// planned, so a size that would exhaust memory or take days is refused with a clear error
/// instead of a bad_alloc after minutes of work.
#pragma once

#include <cstdint>
#include <string>

namespace charmix {

/// The most pixels a frame may have: 2^25 (8K UHD, 7680 x 4320, fits). A frame holds about
/// 40 bytes per pixel while it renders (RGBA, depth, normal, part id, shadow), so 1.4 GB.
inline constexpr uint64_t kMaxFramePixels = uint64_t(1) << 25;

/// The most samples a frame may trace, width x height x spp: 2^36 (8K UHD at 2048 spp).
inline constexpr uint64_t kMaxFrameSamples = uint64_t(1) << 36;

/// The most frames one shot may plan (each frame is three edges and three command stamps).
inline constexpr int kMaxShotFrames = 100000;

/// Why a `width` x `height` frame has more pixels than kMaxFramePixels, or empty.
inline std::string framePixelsOverBudget(int width, int height) {
  const uint64_t pixels = uint64_t(width > 0 ? width : 0) * uint64_t(height > 0 ? height : 0);
  if (pixels <= kMaxFramePixels) return "";
  return std::to_string(width) + " x " + std::to_string(height) + " is " + std::to_string(pixels) +
         " pixels, more than the " + std::to_string(kMaxFramePixels) + " a frame may have";
}

/// Why a `width` x `height` frame at `spp` samples per pixel traces more than
/// kMaxFrameSamples, or empty.
inline std::string frameSamplesOverBudget(int width, int height, int spp) {
  const uint64_t samples = uint64_t(width > 0 ? width : 0) * uint64_t(height > 0 ? height : 0) *
                           uint64_t(spp > 0 ? spp : 0);
  if (samples <= kMaxFrameSamples) return "";
  return std::to_string(width) + " x " + std::to_string(height) + " at " + std::to_string(spp) +
         " spp is " + std::to_string(samples) + " samples, more than the " +
         std::to_string(kMaxFrameSamples) + " a frame may trace";
}

}  // namespace charmix
