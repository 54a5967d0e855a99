#include "shot/t_curve.h"

#include <cstdio>

#include "core/errors.h"

namespace charmix {

TCurve TCurve::constant(double t) {
  TCurve c;
  c.keys_.push_back({0, t, TInterp::Hold});
  return c;
}

TCurve TCurve::keyed(std::vector<TKey> keys) {
  if (keys.empty()) throw ConfigError("t.keys: needs at least one key");
  for (size_t i = 1; i < keys.size(); ++i)
    if (keys[i].frame <= keys[i - 1].frame)
      throw ConfigError("t.keys: frames must increase strictly");
  TCurve c;
  c.keys_ = std::move(keys);
  return c;
}

double TCurve::at(int frame) const {
  if (keys_.empty()) return 0;
  if (frame <= keys_.front().frame) return keys_.front().t;
  if (frame >= keys_.back().frame) return keys_.back().t;
  size_t i = 0;
  while (keys_[i + 1].frame <= frame) ++i;
  const TKey& a = keys_[i];
  const TKey& b = keys_[i + 1];
  if (frame == a.frame) return a.t;  // exact at keys, whatever the interpolation
  double u = double(frame - a.frame) / double(b.frame - a.frame);
  switch (a.interp) {
    case TInterp::Hold: return a.t;
    case TInterp::Smoothstep: u = u * u * (3 - 2 * u); break;
    case TInterp::Linear: break;
  }
  return a.t + (b.t - a.t) * u;
}

bool parseTInterp(const std::string& name, TInterp* out) {
  if (name == "linear") *out = TInterp::Linear;
  else if (name == "smoothstep") *out = TInterp::Smoothstep;
  else if (name == "hold") *out = TInterp::Hold;
  else return false;
  return true;
}

std::string formatT(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f", t);
  std::string s = buf;
  while (s.size() > 1 && s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  if (s == "-0") s = "0";
  return s;
}

}  // namespace charmix
