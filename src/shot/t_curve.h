/// @file t_curve.h
/// @brief The interpolation step t as a function of the frame number: a constant, or
/// keyframes whose interpolation (linear, smoothstep, hold) governs the span that starts at
/// the key. Before the first key t is the first key's value, after the last the last's.
#pragma once

#include <string>
#include <vector>

namespace charmix {

enum class TInterp { Linear, Smoothstep, Hold };

struct TKey {
  int frame = 0;    ///< frame number (integer, strictly increasing along the keys)
  double t = 0;     ///< in [0, 1]: 0 source, 1 target
  TInterp interp = TInterp::Linear;  ///< how t moves from this key to the next
};

class TCurve {
 public:
  TCurve() = default;
  static TCurve constant(double t);
  /// @throws ConfigError when keys is empty or frames do not increase strictly.
  static TCurve keyed(std::vector<TKey> keys);

  /// t at a frame (integer frame numbers; no sub-frame evaluation is needed by shots).
  double at(int frame) const;
  const std::vector<TKey>& keys() const { return keys_; }

 private:
  std::vector<TKey> keys_;  ///< one key at frame 0 for a constant
};

/// "linear" | "smoothstep" | "hold" -> TInterp; false for anything else.
bool parseTInterp(const std::string& name, TInterp* out);

/// t printed for a command line: fixed 6 decimals, trailing zeros trimmed, so an unchanged
/// t gives a byte-identical command (ninja re-runs an edge only when its command changes).
std::string formatT(double t);

}  // namespace charmix
