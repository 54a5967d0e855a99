#include "baseline/baseline.h"

#include <tbb/parallel_for.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>

#include "baseline/conv_wasserstein.h"
#include "baseline/dense_field.h"
#include "baseline/field_ops.h"
#include "baseline/whole_character.h"
#include "core/errors.h"
#include "core/texture.h"
#include "io/file_bytes.h"
#include "io/ply.h"
#include "io/vdb_surface.h"

namespace charmix {
namespace {

constexpr int kHalfWidth = 3;  // voxels of narrow band written
constexpr int kPad = 4;        // lattice points around the union of the two bodies
constexpr const char* kReportFormat = "charmix.baseline-report/1";

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// Samples `value(p)` on the world-aligned lattice of step h over `box` and keeps the
/// narrow band.
template <class F>
SurfaceBand worldBand(const Box& box, double h, const F& value) {
  int lo[3], n[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = static_cast<int>(std::floor(box.min[a] / h));
    n[a] = static_cast<int>(std::ceil(box.max[a] / h)) - lo[a] + 1;
  }
  std::vector<SurfaceBand> slabs(n[0]);
  tbb::parallel_for(0, n[0], [&](int i) {
    SurfaceBand& out = slabs[i];
    for (int j = 0; j < n[1]; ++j)
      for (int k = 0; k < n[2]; ++k) {
        std::array<int, 3> v{lo[0] + i, lo[1] + j, lo[2] + k};
        double val = value(Vec3{double(v[0]), double(v[1]), double(v[2])} * h);
        if (std::abs(val) <= (kHalfWidth + 1) * h) {
          out.ijk.push_back(v);
          out.values.push_back(static_cast<float>(val));
        }
      }
  });
  SurfaceBand band;
  band.voxelSize = h;
  band.halfWidth = kHalfWidth;
  for (const SurfaceBand& slab : slabs) band.append(slab);
  return band;
}

/// Each character's field sampled on the common normalised lattice.
DenseField sampleNormalised(const WholeCharacter& c, std::array<int, 3> n, Vec3 origin, double spacing) {
  DenseField f = DenseField::make(n, origin, spacing, 0.f);
  tbb::parallel_for(0, n[0], [&](int i) {
    for (int j = 0; j < n[1]; ++j)
      for (int k = 0; k < n[2]; ++k)
        f.values[f.index(i, j, k)] = static_cast<float>(c.normalisedValue(f.position(i, j, k)));
  });
  return f;
}

Box normalisedBounds(const WholeCharacter& c) {
  Box b;
  b.extend((c.bounds().min - c.root()) / c.height());
  b.extend((c.bounds().max - c.root()) / c.height());
  return b;
}

/// Linear colours of world points of the output (empty when neither side has colour).
using ColourFn = std::function<Vec3(Vec3)>;

void writeOutputs(const BaselineSettings& s, const SurfaceBand& band, const std::string& source,
                  const std::string& target, BaselineResult* r, const ColourFn& colour = {}) {
  if (band.ijk.empty()) throw InputError(s.source, "", "the " + s.method + " surface is empty at this t");
  char tbuf[32];
  std::snprintf(tbuf, sizeof tbuf, "%.6g", s.t);
  SurfaceMesh mesh;
  SurfaceColours grid;
  if (colour)
    grid = [&](const std::vector<Vec3>& points, std::vector<Vec3>& out) {
      out.assign(points.size(), Vec3{});
      tbb::parallel_for(size_t(0), points.size(), [&](size_t i) { out[i] = colour(points[i]); });
    };
  writeSurface(s.outputPath, band,
               {{"t", tbuf}, {"method", s.method}, {"source", source}, {"target", target}},
               s.meshPath.empty() ? nullptr : &mesh, grid);
  r->bandVoxels = band.ijk.size();
  if (!s.meshPath.empty()) {
    PlyMesh ply;
    ply.positions = mesh.positions;
    ply.triangles = mesh.triangles;
    if (colour) {
      ply.colors.resize(mesh.positions.size());
      tbb::parallel_for(size_t(0), mesh.positions.size(),
                        [&](size_t i) { ply.colors[i] = linearToSrgb8(colour(mesh.positions[i])); });
    }
    writePly(s.meshPath, ply, s.method + " " + source + " -> " + target + " t=" + tbuf);
    r->meshTriangles = mesh.triangles.size();
  }
}

void writeReport(const BaselineSettings& s, const BaselineResult& r) {
  nlohmann::ordered_json j;
  j["format"] = kReportFormat;
  j["method"] = s.method;
  j["source"] = s.source;
  j["target"] = s.target;
  j["t"] = r.t;
  j["output"] = pathForFile(s.outputPath, s.reportPath);
  j["voxel_size"] = r.voxelSize;
  j["lattice"] = {r.lattice[0], r.lattice[1], r.lattice[2]};
  j["lattice_spacing"] = r.latticeSpacing;
  j["seconds"] = {{"load", r.loadSeconds}, {"method", r.methodSeconds}, {"total", r.seconds}};
  if (s.method == "levelset-morph")
    j["morph"] = {{"total_time", r.morphTotalTime}, {"time", r.morphTime}, {"cfl_steps", r.iterations},
                  {"residual_voxels", r.morphResidual}, {"converged", r.morphConverged},
                  {"finish_t", r.morphFinishT}};
  if (s.method == "conv-wasserstein")
    j["sinkhorn"] = {{"iterations", r.iterations}, {"sigma_voxels", r.sigma}};
  j["band_voxels"] = r.bandVoxels;
  j["mesh_triangles"] = r.meshTriangles;
  writeFileAtomic(s.reportPath, j.dump(2) + "\n");
}

}  // namespace

int defaultResolution(const std::string& method) { return method == "conv-wasserstein" ? 64 : 96; }

BaselineResult runBaseline(const BaselineSettings& s) {
  const auto t0 = Clock::now();
  const bool reference = s.method == "reference";
  if (!reference && s.method != "sdf-lerp" && s.method != "levelset-morph" && s.method != "conv-wasserstein")
    throw ConfigError("--method: '" + s.method +
                      "' is not one of sdf-lerp, levelset-morph, conv-wasserstein, reference");
  if (!(s.t >= 0 && s.t <= 1)) throw ConfigError("--t: outside [0, 1]");
  if (s.source.empty()) throw ConfigError("--source is required");
  if (!reference && s.target.empty()) throw ConfigError("--target is required");
  if (s.outputPath.empty()) throw ConfigError("-o OUT.vdb is required");
  const int res = s.resolution > 0 ? s.resolution : defaultResolution(s.method);
  if (res < 16 || res > 512) throw ConfigError("--resolution: expected 16 to 512");
  checkReplaceable(s.outputPath, "surface", s.force);
  if (!s.meshPath.empty()) checkReplaceable(s.meshPath, kPlyMarker, s.force);
  if (!s.reportPath.empty()) checkReplaceable(s.reportPath, kReportFormat, s.force);

  BaselineResult r;
  r.t = s.t;
  WholeCharacter a = WholeCharacter::load(s.source, s.voxelizeResolution);
  if (reference) {
    const double h = a.voxelSize();
    Box box = a.bounds();
    const double pad = (kHalfWidth + 2) * h;
    box.min -= Vec3{pad, pad, pad};
    box.max += Vec3{pad, pad, pad};
    r.loadSeconds = since(t0);
    auto tm = Clock::now();
    SurfaceBand band = worldBand(box, h, [&](Vec3 x) { return a.value(x); });
    r.methodSeconds = since(tm);
    r.voxelSize = h;
    ColourFn own;
    if (a.hasColour()) own = [&](Vec3 x) { return a.colourAt(x); };
    writeOutputs(s, band, a.name(), a.name(), &r, own);
    r.seconds = since(t0);
    if (!s.reportPath.empty()) writeReport(s, r);
    return r;
  }
  WholeCharacter b = WholeCharacter::load(s.target, s.voxelizeResolution);

  // The common lattice over both normalised bodies.
  Box box = normalisedBounds(a);
  Box nb = normalisedBounds(b);
  box.extend(nb.min);
  box.extend(nb.max);
  const Vec3 ext = box.extents();
  // `res` points per rest height, whatever the pair's extent: a long quadruped must not
  // leave a biped too few voxels for its arms.
  const double spacing = 1.0 / res;
  std::array<int, 3> n;
  for (int ax = 0; ax < 3; ++ax) {
    n[ax] = static_cast<int>(std::ceil(ext[ax] / spacing)) + 2 * kPad + 1;
    if (n[ax] > 2048)
      throw InputError(ext[ax] > normalisedBounds(a).extents()[ax] ? s.target : s.source, "bounds",
                       "the two bodies span " + std::to_string(ext[ax]) + " rest heights on one axis; lower --resolution");
  }
  const Vec3 origin = box.min - Vec3{1, 1, 1} * (kPad * spacing);
  DenseField fa = sampleNormalised(a, n, origin, spacing);
  DenseField fb = sampleNormalised(b, n, origin, spacing);
  // The part fields are distances only near the surface: make both true distances over
  // the lattice (a lerp of clamped fields moves its zero set), keeping the exact band.
  redistance(fa, 1.5 * spacing);
  redistance(fb, 1.5 * spacing);
  r.loadSeconds = since(t0);
  r.latticeSpacing = spacing;
  for (int ax = 0; ax < 3; ++ax) r.lattice[ax] = n[ax];

  const auto tm = Clock::now();
  DenseField f;
  if (s.method == "sdf-lerp") {
    f = fa;
    for (size_t x = 0; x < f.size(); ++x) f.values[x] += static_cast<float>(s.t) * (fb.values[x] - fa.values[x]);
  } else if (s.method == "levelset-morph") {
    MorphStats st;
    f = morphLevelSet(fa, fb, s.t, MorphSettings{}, &st);
    r.iterations = static_cast<int>(st.cflSteps);
    r.morphTotalTime = st.totalTime;
    r.morphTime = st.time;
    r.morphResidual = st.residual;
    r.morphConverged = st.converged;
    r.morphFinishT = st.finishT;
  } else {
    WassersteinSettings ws;
    ws.sigma = s.sigma;
    ws.maxIterations = s.iterations;
    WassersteinStats st;
    f = convWassersteinInterpolate(fa, fb, s.t, ws, &st);
    redistance(f, 0);
    r.iterations = st.iterations;
    r.sigma = st.sigma;
  }
  r.methodSeconds = since(tm);

  // Back to the world at the lerped placement.
  const Vec3 root = lerp(a.root(), b.root(), s.t);
  const double scale = a.height() + (b.height() - a.height()) * s.t;
  const double h = spacing * scale;
  r.voxelSize = h;
  Box world;
  world.extend(root + origin * scale);
  world.extend(root + (origin + Vec3{double(n[0] - 1), double(n[1] - 1), double(n[2] - 1)} * spacing) * scale);
  SurfaceBand band = worldBand(world, h, [&](Vec3 x) { return f.sample((x - root) / scale, 1e30) * scale; });
  // Colour: each side's at the normalised point's place on that side, the nearest point
  // of its rest surface (the baselines know no parts to map through), lerped by t.
  ColourFn colour;
  if (a.hasColour() || b.hasColour())
    colour = [&](Vec3 x) {
      const Vec3 q = (x - root) / scale;
      const Vec3 ca = a.colourAt(a.root() + q * a.height()), cb = b.colourAt(b.root() + q * b.height());
      return ca + (cb - ca) * s.t;
    };
  writeOutputs(s, band, a.name(), b.name(), &r, colour);
  r.seconds = since(t0);
  if (!s.reportPath.empty()) writeReport(s, r);
  return r;
}

}  // namespace charmix
