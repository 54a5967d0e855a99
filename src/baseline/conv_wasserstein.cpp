#include "baseline/conv_wasserstein.h"

#include <tbb/parallel_for.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/errors.h"

namespace charmix {
namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();
// Terms this far below a sum's largest add less than 1e-17 of it: skipped.
constexpr double kNegligible = 40;

/// log(K * exp(f)) on the lattice for the separable Gaussian K, as three exact 1D
/// log-sum-exp passes: out_i = m_i + log sum_j exp(f_j - c(i - j) - m_i), with
/// c(d) = d^2 / 2 sigma^2 and m_i the largest term, so nothing under- or overflows however
/// small the kernel and however far the mass travels (the log-domain stabilisation).
class LogConvolution {
 public:
  LogConvolution(std::array<int, 3> n, double sigma) : n_(n) {
    const int len = std::max({n[0], n[1], n[2]});
    cost_.resize(len);
    for (int d = 0; d < len; ++d) cost_[d] = double(d) * d / (2 * sigma * sigma);
  }

  void apply(const std::vector<double>& in, std::vector<double>& out) const {
    out = in;
    for (int a = 0; a < 3; ++a) pass(a, out);
  }

 private:
  void pass(int axis, std::vector<double>& f) const {
    const int len = n_[axis];
    const size_t stride = axis == 0 ? size_t(n_[1]) * n_[2] : axis == 1 ? size_t(n_[2]) : 1;
    const int o1 = axis == 0 ? n_[1] : n_[0], o2 = axis == 2 ? n_[1] : n_[2];
    tbb::parallel_for(0, o1, [&](int u) {
      std::vector<double> line(len), out(len);
      std::vector<int> live;
      for (int w = 0; w < o2; ++w) {
        size_t base = axis == 0 ? (size_t(u) * n_[2] + w)
                    : axis == 1 ? (size_t(u) * n_[1] * n_[2] + w)
                                : (size_t(u) * n_[1] + w) * n_[2];
        live.clear();
        for (int j = 0; j < len; ++j) {
          line[j] = f[base + j * stride];
          if (line[j] != kNegInf) live.push_back(j);
        }
        if (live.empty()) continue;  // an empty line stays empty
        for (int i = 0; i < len; ++i) {
          double m = kNegInf;
          for (int j : live) m = std::max(m, line[j] - cost_[std::abs(i - j)]);
          double sum = 0;
          for (int j : live) {
            double e = line[j] - cost_[std::abs(i - j)] - m;
            if (e > -kNegligible) sum += std::exp(e);
          }
          out[i] = m + std::log(sum);
        }
        for (int i = 0; i < len; ++i) f[base + i * stride] = out[i];
      }
    });
  }

  std::array<int, 3> n_;
  std::vector<double> cost_;  // c(d), d in lattice steps
};

/// log of a density normalised to mass 1 (-inf where it is 0).
std::vector<double> logDensity(const DenseField& mu, const char* name) {
  double mass = 0;
  for (float v : mu.values) {
    if (v < 0 || !std::isfinite(v)) throw ConfigError(std::string(name) + ": density values must be finite and >= 0");
    mass += v;
  }
  if (mass <= 0) throw ConfigError(std::string(name) + ": the density is empty");
  std::vector<double> l(mu.size());
  for (size_t i = 0; i < l.size(); ++i) l[i] = mu.values[i] > 0 ? std::log(mu.values[i] / mass) : kNegInf;
  return l;
}

/// Sum of f(x) over x in [0, M), over TBB.
template <class F>
double sumOver(size_t M, const F& f) {
  return tbb::parallel_reduce(
      tbb::blocked_range<size_t>(0, M), 0.0,
      [&](const tbb::blocked_range<size_t>& r, double acc) {
        for (size_t x = r.begin(); x < r.end(); ++x) acc += f(x);
        return acc;
      },
      [](double a, double b) { return a + b; });
}

/// Entropy -sum p log p of p = exp(beta * l) normalised (l a log-density), and the
/// log-normaliser of exp(beta * l).
double entropy(const std::vector<double>& l, double beta, double* logMass) {
  double m = beta * *std::max_element(l.begin(), l.end());
  const double lz = m + std::log(sumOver(l.size(), [&](size_t x) { return std::exp(beta * l[x] - m); }));
  double h = -sumOver(l.size(), [&](size_t x) {
    double lp = beta * l[x] - lz;
    return lp > -745 ? std::exp(lp) * lp : 0.0;
  });
  if (logMass) *logMass = lz;
  return h;
}

}  // namespace

DenseField wassersteinBarycentre(const DenseField& mu0, const DenseField& mu1, double t,
                                 const WassersteinSettings& s, WassersteinStats* stats) {
  auto start = std::chrono::steady_clock::now();
  if (mu0.n != mu1.n) throw ConfigError("conv-wasserstein: the two densities are on different lattices");
  WassersteinStats st;
  st.sigma = s.sigma > 0 ? s.sigma : 1.0;
  if (st.sigma < 0.25) throw ConfigError("--sigma: " + std::to_string(st.sigma) + " voxels is below 0.25");
  const LogConvolution conv(mu0.n, st.sigma);
  const size_t M = mu0.size();
  const std::vector<double> lmu[2] = {logDensity(mu0, "source"), logDensity(mu1, "target")};
  const double alpha[2] = {1 - t, t};
  const double maxEntropy = std::isfinite(s.entropyBound)
                                ? s.entropyBound
                                : std::max(entropy(lmu[0], 1, nullptr), entropy(lmu[1], 1, nullptr));
  std::vector<double> lv[2] = {std::vector<double>(M, 0.0), std::vector<double>(M, 0.0)};
  std::vector<double> lw[2] = {std::vector<double>(M), std::vector<double>(M)};
  std::vector<double> ld[2] = {std::vector<double>(M), std::vector<double>(M)};
  std::vector<double> bar(M, kNegInf), prev(M, kNegInf), tmp;
  // [SdGP*15] Algorithm 2 in logs: w_i = mu_i / K v_i, d_i = v_i K w_i,
  // mu = prod d_i^alpha_i, v_i *= mu / d_i.
  for (st.iterations = 0; st.iterations < s.maxIterations;) {
    for (int i = 0; i < 2; ++i) {
      if (alpha[i] == 0) continue;
      conv.apply(lv[i], tmp);
      tbb::parallel_for(size_t(0), M, [&](size_t x) { lw[i][x] = lmu[i][x] - tmp[x]; });
      conv.apply(lw[i], tmp);
      tbb::parallel_for(size_t(0), M, [&](size_t x) { ld[i][x] = lv[i][x] + tmp[x]; });
    }
    tbb::parallel_for(size_t(0), M, [&](size_t x) {
      double b = 0;
      for (int i = 0; i < 2; ++i)
        if (alpha[i] != 0) b += alpha[i] * ld[i][x];
      bar[x] = b;
    });
    const double h = entropy(bar, 1, nullptr);
    if (s.sharpen && h > maxEntropy) {
      // Sharpening: bar^beta with beta >= 1 chosen by bisection so the entropy of the
      // normalised result is maxEntropy (entropy falls as beta grows).
      double lo = 1, hi = 2;
      while (entropy(bar, hi, nullptr) > maxEntropy && hi < 64) hi *= 2;
      for (int it = 0; it < 16 && hi - lo > 1e-4 * lo; ++it) {
        double mid = 0.5 * (lo + hi);
        (entropy(bar, mid, nullptr) > maxEntropy ? lo : hi) = mid;
      }
      double lz = 0;
      entropy(bar, hi, &lz);
      tbb::parallel_for(size_t(0), M, [&](size_t x) { bar[x] = hi * bar[x] - lz; });
    }
    for (int i = 0; i < 2; ++i)
      if (alpha[i] != 0)
        tbb::parallel_for(size_t(0), M, [&](size_t x) { lv[i][x] += bar[x] - ld[i][x]; });
    ++st.iterations;
    double z = 0;
    entropy(bar, 1, &z);
    const double change = sumOver(M, [&](size_t x) { return std::abs(std::exp(bar[x] - z) - std::exp(prev[x])); });
    tbb::parallel_for(size_t(0), M, [&](size_t x) { prev[x] = bar[x] - z; });
    st.change = change;
    if (change < s.tolerance) break;
  }
  DenseField out = mu0;
  for (size_t x = 0; x < M; ++x) out.values[x] = static_cast<float>(std::max(prev[x], -1e30));
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (stats) *stats = st;
  return out;
}

DenseField convWassersteinInterpolate(const DenseField& sdf0, const DenseField& sdf1, double t,
                                      const WassersteinSettings& s, WassersteinStats* stats) {
  auto occupancy = [](const DenseField& sdf, double* volume) {
    DenseField d = sdf;
    *volume = 0;
    for (float& v : d.values) {
      v = static_cast<float>(std::clamp(0.5 - v / sdf.spacing, 0.0, 1.0));
      *volume += v;
    }
    return d;
  };
  double v0 = 0, v1 = 0;
  DenseField mu0 = occupancy(sdf0, &v0), mu1 = occupancy(sdf1, &v1);
  const double r = std::cbrt(v0) + (std::cbrt(v1) - std::cbrt(v0)) * t;
  // Sharpen toward the entropy the volume model gives: a uniform density on volume V has
  // entropy log V, so log V_t plus each input's excess over log V_i, lerped. At t = 0 and 1
  // that is the input's own entropy; the larger of the two ([SdGP*15]) would let the
  // smaller shape's endpoint keep the blur of the larger one's.
  WassersteinSettings ws = s;
  if (ws.sharpen && !std::isfinite(ws.entropyBound)) {
    const double e0 = entropy(logDensity(mu0, "source"), 1, nullptr) - std::log(v0);
    const double e1 = entropy(logDensity(mu1, "target"), 1, nullptr) - std::log(v1);
    ws.entropyBound = 3 * std::log(r) + (1 - t) * e0 + t * e1;
  }
  DenseField lbar = wassersteinBarycentre(mu0, mu1, t, ws, stats);
  const size_t inside = std::min(lbar.size() - 1, static_cast<size_t>(std::llround(r * r * r)));
  // The iso level: the log-density above which `inside` voxels lie, halfway between the
  // last voxel in and the first out.
  std::vector<float> sorted = lbar.values;
  std::nth_element(sorted.begin(), sorted.begin() + inside, sorted.end(), std::greater<float>());
  const float first_out = sorted[inside];
  const float last_in = inside > 0 ? *std::min_element(sorted.begin(), sorted.begin() + inside) : first_out;
  const float level = 0.5f * (first_out + last_in);
  // Negative inside, zero at the level, in density rather than log-density: the zero
  // crossing between two lattice points then falls where the density does, as an
  // occupancy's surface does at its half (log-density drops steeply past a sharp edge
  // and would pull the surface in toward the last point inside).
  DenseField f = lbar;
  for (float& v : f.values) v = static_cast<float>(1 - std::exp(std::min(double(v) - level, 80.0)));
  return f;
}

}  // namespace charmix
