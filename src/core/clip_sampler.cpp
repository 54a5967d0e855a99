#include "core/clip_sampler.h"

#include "core/errors.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <functional>

namespace charmix {
namespace {

/// Key interval containing `t`: k with times[k] <= t < times[k+1], and the fraction.
void locate(const std::vector<float>& times, double t, size_t* k, double* s) {
  if (t <= times.front() || times.size() == 1) {
    *k = 0;
    *s = 0;
    return;
  }
  if (t >= times.back()) {
    *k = times.size() - 1;
    *s = 0;
    return;
  }
  size_t hi = std::upper_bound(times.begin(), times.end(), static_cast<float>(t)) - times.begin();
  // upper_bound on floats may land on an equal key: step back so times[k] <= t.
  while (hi > 0 && times[hi - 1] > t) --hi;
  *k = hi - 1;
  double t0 = times[*k], t1 = times[*k + 1];
  *s = t1 > t0 ? (t - t0) / (t1 - t0) : 0;
}

void sampleChannel(const Channel& c, double t, double* out, int n) {
  size_t k;
  double s;
  locate(c.times, t, &k, &s);
  const bool cubic = c.interpolation == Interpolation::CubicSpline;
  const int stride = cubic ? 3 * n : n;
  auto value = [&](size_t key, int i) { return c.values[key * stride + (cubic ? n : 0) + i]; };
  if (s == 0 || c.interpolation == Interpolation::Step || k + 1 >= c.times.size()) {
    for (int i = 0; i < n; ++i) out[i] = value(k, i);
    return;
  }
  if (cubic) {
    double dt = c.times[k + 1] - c.times[k];
    double s2 = s * s, s3 = s2 * s;
    double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2,
           h11 = s3 - s2;
    for (int i = 0; i < n; ++i) {
      double outTangent = c.values[k * stride + 2 * n + i];
      double inTangent = c.values[(k + 1) * stride + i];
      out[i] = h00 * value(k, i) + h10 * dt * outTangent + h01 * value(k + 1, i) +
               h11 * dt * inTangent;
    }
    return;
  }
  if (c.path == ChannelPath::Rotation) {
    Quat a{value(k, 0), value(k, 1), value(k, 2), value(k, 3)};
    Quat b{value(k + 1, 0), value(k + 1, 1), value(k + 1, 2), value(k + 1, 3)};
    Quat q = slerp(normalize(a), normalize(b), s);
    out[0] = q.x, out[1] = q.y, out[2] = q.z, out[3] = q.w;
    return;
  }
  for (int i = 0; i < n; ++i) out[i] = value(k, i) + (value(k + 1, i) - value(k, i)) * s;
}

}  // namespace

std::vector<Trs> sampleClip(const Character& ch, const Clip& clip, double time) {
  std::vector<Trs> local(ch.nodes.size());
  for (size_t i = 0; i < ch.nodes.size(); ++i) local[i] = ch.nodes[i].trs;
  for (const Channel& c : clip.channels) {
    if (c.node < 0 || c.node >= static_cast<int>(local.size()) || c.times.empty()) continue;
    double v[4];
    Trs& trs = local[c.node];
    switch (c.path) {
      case ChannelPath::Translation:
        sampleChannel(c, time, v, 3);
        trs.translation = {v[0], v[1], v[2]};
        break;
      case ChannelPath::Rotation:
        sampleChannel(c, time, v, 4);
        trs.rotation = normalize(Quat{v[0], v[1], v[2], v[3]});
        break;
      case ChannelPath::Scale:
        sampleChannel(c, time, v, 3);
        trs.scale = {v[0], v[1], v[2]};
        break;
    }
  }
  return local;
}

std::vector<Mat4> nodeWorldMatrices(const Character& ch, const std::vector<Trs>& local,
                                    const Clip* clip) {
  const size_t n = ch.nodes.size();
  std::vector<char> animated(n, 0);
  if (clip)
    for (const Channel& c : clip->channels)
      if (c.node >= 0 && c.node < static_cast<int>(n)) animated[c.node] = 1;
  std::vector<Mat4> world(n);
  std::vector<char> done(n, 0);
  std::function<const Mat4&(size_t)> get = [&](size_t i) -> const Mat4& {
    if (!done[i]) {
      const SceneNode& s = ch.nodes[i];
      Mat4 l = (s.hasMatrix && !animated[i]) ? s.matrix : toMat4(local[i]);
      world[i] = s.parent >= 0 ? get(static_cast<size_t>(s.parent)) * l : l;
      done[i] = 1;
    }
    return world[i];
  };
  for (size_t i = 0; i < n; ++i) get(i);
  return world;
}

std::vector<Mat4> boneWorldMatrices(const Character& ch, const Clip& clip, double time) {
  std::vector<Mat4> nodes = nodeWorldMatrices(ch, sampleClip(ch, clip, time), &clip);
  std::vector<Mat4> out;
  out.reserve(ch.skeleton.bones.size());
  for (const Bone& b : ch.skeleton.bones) out.push_back(nodes[b.node]);
  return out;
}

std::vector<Mat4> boneLocalMatrices(const Character& ch, const Clip& clip, double time) {
  std::vector<Mat4> world = boneWorldMatrices(ch, clip, time);
  std::vector<Mat4> out(world.size());
  for (size_t i = 0; i < world.size(); ++i) {
    int p = ch.skeleton.bones[i].parent;
    out[i] = p >= 0 ? inverseAffine(world[p]) * world[i] : world[i];
  }
  return out;
}

const Clip& findCharacterClip(const Character& ch, const std::string& spec,
                              const std::string& file) {
  if (!spec.empty() && spec[0] == '#') {
    int idx = -1;
    try {
      idx = std::stoi(spec.substr(1));
    } catch (...) {
    }
    for (const Clip& c : ch.clips)
      if (c.index == idx) return c;
  } else {
    for (const Clip& c : ch.clips)
      if (c.name == spec) return c;
  }
  std::string names;
  for (const Clip& c : ch.clips)
    names += (names.empty() ? "" : ", ") + (c.name.empty() ? "#" + std::to_string(c.index) : c.name);
  throw InputError(file, "animations",
                   "no clip '" + spec + "' (has: " + (names.empty() ? "none" : names) + ")");
}

double characterClipTime(const Clip& c, double frame, double fps, bool loop, const std::string& file) {
  double t = frame / fps;
  if (loop) return c.start + (c.duration > 0 ? std::fmod(t, c.duration) : 0.0);  // a pose clip holds
  if (t > c.duration + 0.01 / fps) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "frame %g at %g fps is %.4g s, past the end of clip '%s' (%.4g s) and not looped",
                  frame, fps, t, c.name.empty() ? ("#" + std::to_string(c.index)).c_str() : c.name.c_str(),
                  c.duration);
    throw InputError(file, "animations[" + std::to_string(c.index) + "]", buf);
  }
  return c.start + std::min(t, c.duration);
}

}  // namespace charmix
