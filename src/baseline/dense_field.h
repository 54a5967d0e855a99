/// @file dense_field.h
/// @brief A scalar field on a dense axis-aligned lattice: the common grid on which the
/// rig-oblivious baselines interpolate two whole characters.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "core/math.h"

namespace charmix {

struct DenseField {
  std::array<int, 3> n{0, 0, 0};  ///< lattice points per axis
  Vec3 origin;                    ///< position of point (0, 0, 0), in the field's space
  double spacing = 0;             ///< lattice step, same units as `origin`
  /// #n[0]*n[1]*n[2] values, point (i, j, k) at index (i * n[1] + j) * n[2] + k.
  std::vector<float> values;

  /// A lattice of n points per axis from `origin`, every value set to `fill`.
  static DenseField make(std::array<int, 3> n, Vec3 origin, double spacing, float fill);
  size_t size() const { return size_t(n[0]) * n[1] * n[2]; }
  size_t index(int i, int j, int k) const { return (size_t(i) * n[1] + j) * n[2] + k; }
  Vec3 position(int i, int j, int k) const {
    return origin + Vec3{double(i), double(j), double(k)} * spacing;
  }
  /// Trilinear value at `p` (same space as `origin`); `outside` beyond the lattice.
  double sample(Vec3 p, double outside) const;
};

}  // namespace charmix
