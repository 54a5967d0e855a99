#include "baseline/field_ops.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/FastSweeping.h>
#include <openvdb/tools/LevelSetMorph.h>
#include <openvdb/tools/SignedFloodFill.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <vector>

namespace charmix {
namespace {

void initVdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

openvdb::math::Transform::Ptr latticeTransform(const DenseField& f) {
  auto xf = openvdb::math::Transform::createLinearTransform(f.spacing);
  xf->postTranslate(openvdb::Vec3d(f.origin.x, f.origin.y, f.origin.z));
  return xf;
}

/// A narrow-band level set holding the field's values within halfWidth voxels.
openvdb::FloatGrid::Ptr toLevelSet(const DenseField& f, int halfWidth) {
  const float bg = static_cast<float>(halfWidth * f.spacing);
  auto grid = openvdb::FloatGrid::create(bg);
  grid->setTransform(latticeTransform(f));
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  auto acc = grid->getAccessor();
  for (int i = 0; i < f.n[0]; ++i)
    for (int j = 0; j < f.n[1]; ++j)
      for (int k = 0; k < f.n[2]; ++k) {
        float v = f.values[f.index(i, j, k)];
        if (std::abs(v) < bg) acc.setValue(openvdb::Coord(i, j, k), v);
      }
  openvdb::tools::signedFloodFill(grid->tree());
  return grid;
}

/// The grid's values on the lattice; beyond its narrow band, plus or minus `beyond`.
DenseField fromGrid(const openvdb::FloatGrid& grid, const DenseField& like, float beyond) {
  DenseField out = like;
  auto acc = grid.getConstAccessor();
  for (int i = 0; i < like.n[0]; ++i)
    for (int j = 0; j < like.n[1]; ++j)
      for (int k = 0; k < like.n[2]; ++k) {
        float v = 0;
        bool on = acc.probeValue(openvdb::Coord(i, j, k), v);
        out.values[out.index(i, j, k)] = on ? v : std::copysign(beyond, v);
      }
  return out;
}

/// p95 of |phi_a - phi_b| over the voxels within one voxel of either zero set, voxels.
double residual(const openvdb::FloatGrid& a, const openvdb::FloatGrid& b, double spacing) {
  std::vector<float> d;
  auto collect = [&](const openvdb::FloatGrid& near, const openvdb::FloatGrid& other) {
    auto acc = other.getConstAccessor();
    for (auto it = near.cbeginValueOn(); it; ++it)
      if (std::abs(*it) <= spacing)
        d.push_back(std::abs(*it - acc.getValue(it.getCoord())) / static_cast<float>(spacing));
  };
  collect(a, b);
  collect(b, a);
  if (d.empty()) return 0;
  auto mid = d.begin() + static_cast<long>(0.95 * (d.size() - 1));
  std::nth_element(d.begin(), mid, d.end());
  return *mid;
}

/// Lattice points where the two level sets disagree on inside and outside.
size_t mismatch(const openvdb::FloatGrid& a, const openvdb::FloatGrid& b, const std::array<int, 3>& n) {
  auto pa = a.getConstAccessor();
  auto pb = b.getConstAccessor();
  size_t count = 0;
  for (int i = 0; i < n[0]; ++i)
    for (int j = 0; j < n[1]; ++j)
      for (int k = 0; k < n[2]; ++k) {
        openvdb::Coord c(i, j, k);
        if ((pa.getValue(c) < 0) != (pb.getValue(c) < 0)) ++count;
      }
  return count;
}

}  // namespace

void redistance(DenseField& field, double keepBand) {
  initVdb();
  // A background no value takes keeps every voxel active, so the sweep covers the lattice.
  auto grid = openvdb::FloatGrid::create(std::numeric_limits<float>::max());
  grid->setTransform(latticeTransform(field));
  bool inside = false, outside = false;
  {
    auto acc = grid->getAccessor();
    for (int i = 0; i < field.n[0]; ++i)
      for (int j = 0; j < field.n[1]; ++j)
        for (int k = 0; k < field.n[2]; ++k) {
          float v = field.values[field.index(i, j, k)];
          (v < 0 ? inside : outside) = true;
          acc.setValue(openvdb::Coord(i, j, k), v);
        }
  }
  if (!inside || !outside) return;
  openvdb::FloatGrid::Ptr swept = openvdb::tools::sdfToSdf(*grid, 0.0f, 1);
  auto acc = swept->getConstAccessor();
  for (int i = 0; i < field.n[0]; ++i)
    for (int j = 0; j < field.n[1]; ++j)
      for (int k = 0; k < field.n[2]; ++k) {
        float& v = field.values[field.index(i, j, k)];
        if (std::abs(v) <= keepBand) continue;
        float s = acc.getValue(openvdb::Coord(i, j, k));
        if (std::isfinite(s)) v = std::copysign(std::abs(s), v);
      }
}

DenseField morphLevelSet(const DenseField& source, const DenseField& target, double t,
                         const MorphSettings& s, MorphStats* stats) {
  initVdb();
  MorphStats st;
  // Beyond the band the output reads a little more than the band's width, so that a
  // resampled band around the zero set does not take in the flat background.
  const float beyond = static_cast<float>((s.halfWidth + 2) * source.spacing);
  openvdb::FloatGrid::Ptr dst = toLevelSet(target, s.halfWidth);
  openvdb::FloatGrid::Ptr phi = toLevelSet(source, s.halfWidth);
  using Morph = openvdb::tools::LevelSetMorphing<openvdb::FloatGrid>;
  auto advect = [&](openvdb::FloatGrid& g, double t0, double t1) {
    Morph morph(g, *dst);
    morph.setSpatialScheme(openvdb::math::HJWENO5_BIAS);
    morph.setTemporalScheme(openvdb::math::TVD_RK2);
    st.cflSteps += morph.advect(static_cast<float>(t0), static_cast<float>(t1));
  };
  if (s.fixedTime >= 0) {
    if (s.fixedTime > 0) advect(*phi, 0, s.fixedTime);
    st.totalTime = st.time = s.fixedTime;
    st.residual = residual(*phi, *dst, source.spacing);
    st.converged = st.residual <= s.tolerance;
    if (stats) *stats = st;
    return fromGrid(*phi, source, beyond);
  }
  // Pass 1: advect in chunks to find T*, keeping a copy at every chunk boundary. The p95
  // residual saturates at the band width while pieces are far apart, so progress is judged
  // by the volume still on the wrong side (lattice points whose signs differ).
  std::vector<openvdb::FloatGrid::Ptr> snapshots{phi->deepCopy()};
  double time = 0, best = residual(*phi, *dst, source.spacing), bestTime = 0;
  size_t wrong = mismatch(*phi, *dst, source.n);
  st.residual = best;
  while (best > s.tolerance && time < s.maxTime) {
    advect(*phi, time, time + s.chunk);
    time += s.chunk;
    snapshots.push_back(phi->deepCopy());
    best = std::min(best, residual(*phi, *dst, source.spacing));
    size_t w = mismatch(*phi, *dst, source.n);
    if (w < 0.99 * wrong) {
      wrong = w;
      bestTime = time;
    }
    if (time - bestTime >= 8 * s.chunk) break;  // stalled: no 1% gain in 8 chunks
  }
  if (best <= s.tolerance) bestTime = time;
  st.converged = best <= s.tolerance;
  st.totalTime = bestTime;
  st.residual = best;
  // Where the front ends: a chunk boundary (bestTime is one), so a snapshot holds it.
  const size_t endChunk = std::min(snapshots.size() - 1, static_cast<size_t>(std::llround(bestTime / s.chunk)));
  const openvdb::FloatGrid& reached = *snapshots[endChunk];
  // The front cannot create a piece of the target it does not touch (a limb held out from
  // the body, a thin part narrower than the band), so it stops short. t is the share of
  // the way travelled, measured as the volume on the wrong side (the symmetric difference
  // of the insides, a metric): advection covers t in [0, tau], tau = |A0 ^ A*| / (|A0 ^ A*|
  // + |A* ^ A1|), and a lerp of the reached shape's distance into the target's covers
  // [tau, 1]. Continuous at tau, the target at t = 1; a converged morph has tau near 1.
  const double moved = static_cast<double>(mismatch(*snapshots[0], reached, source.n));
  const double left = static_cast<double>(mismatch(reached, *dst, source.n));
  st.finishT = moved + left > 0 ? moved / (moved + left) : 1.0;
  const double tc = std::clamp(t, 0.0, 1.0);
  if (tc > st.finishT) {
    st.time = st.totalTime;
    DenseField from = fromGrid(reached, source, beyond);
    redistance(from, 1.5 * source.spacing);  // a distance over the lattice, as target is
    const float w = static_cast<float>((tc - st.finishT) / (1 - st.finishT));
    for (size_t x = 0; x < from.size(); ++x) from.values[x] += w * (target.values[x] - from.values[x]);
    if (stats) *stats = st;
    return from;
  }
  // Pass 2: from the last snapshot at or before (t / tau) T*, advect the remainder.
  st.time = st.finishT > 0 ? tc / st.finishT * st.totalTime : 0;
  size_t k = std::min(snapshots.size() - 1, static_cast<size_t>(std::floor(st.time / s.chunk + 1e-9)));
  openvdb::FloatGrid::Ptr out = snapshots[k]->deepCopy();
  double rest = st.time - k * s.chunk;
  if (rest > 1e-9) advect(*out, k * s.chunk, st.time);
  if (stats) *stats = st;
  return fromGrid(*out, source, beyond);
}

}  // namespace charmix
