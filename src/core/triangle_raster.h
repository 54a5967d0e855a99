/// @file triangle_raster.h
/// @brief Scan conversion of one screen-space triangle, for the small software previews
/// (segment parts, correspondence images): visits every pixel whose centre it covers.
#pragma once

#include <algorithm>
#include <cmath>

namespace charmix {

/// Calls plot(px, py, z) for each pixel centre (px + 0.5, py + 0.5) inside the triangle
/// (X[i], Y[i]) in pixels, clipped to [xmin, xmax] x [ymin, ymax]; z interpolates Z[i].
/// Degenerate triangles plot nothing.
template <class Plot>
void rasterizeTriangle(const double X[3], const double Y[3], const double Z[3], int xmin, int xmax,
                       int ymin, int ymax, Plot&& plot) {
  const double area = (X[1] - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[1] - Y[0]);
  if (std::abs(area) < 1e-12) return;
  const int x0 = std::max(xmin, static_cast<int>(std::floor(std::min({X[0], X[1], X[2]}))));
  const int x1 = std::min(xmax, static_cast<int>(std::ceil(std::max({X[0], X[1], X[2]}))));
  const int y0 = std::max(ymin, static_cast<int>(std::floor(std::min({Y[0], Y[1], Y[2]}))));
  const int y1 = std::min(ymax, static_cast<int>(std::ceil(std::max({Y[0], Y[1], Y[2]}))));
  for (int py = y0; py <= y1; ++py)
    for (int px = x0; px <= x1; ++px) {
      const double sx = px + 0.5, sy = py + 0.5;
      const double w0 = ((X[1] - sx) * (Y[2] - sy) - (X[2] - sx) * (Y[1] - sy)) / area;
      const double w1 = ((X[2] - sx) * (Y[0] - sy) - (X[0] - sx) * (Y[2] - sy)) / area;
      const double w2 = 1 - w0 - w1;
      if (w0 < 0 || w1 < 0 || w2 < 0) continue;
      plot(px, py, w0 * Z[0] + w1 * Z[1] + w2 * Z[2]);
    }
}

}  // namespace charmix
