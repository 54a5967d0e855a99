/// @file surface_distance.h
/// @brief Chamfer distance between two surfaces: distances from points spread uniformly
/// by area over one surface to the nearest point of the other, both directions.
#pragma once

#include <cstdint>
#include <vector>

#include "eval/eval_surface.h"

namespace charmix {

/// Statistics of one direction's point-to-surface distances, world units.
struct DistanceStats {
  double mean = 0, p90 = 0, p95 = 0, p99 = 0, max = 0;
  int samples = 0;
  /// Share (0..1) of the samples farther than `farDistance` from the other surface; 0 when
  /// no threshold was given.
  double farShare = 0;
  double farDistance = 0;  ///< world units; 0: farShare not measured
};

struct ChamferDistance {
  DistanceStats aToB, bToA;
  /// With bOuterOnly: the share of b's samples left out as inside b's own solid.
  double bInnerShare = 0;
  double mean() const { return 0.5 * (aToB.mean + bToA.mean); }  ///< symmetric Chamfer
  double p90() const { return aToB.p90 > bToA.p90 ? aToB.p90 : bToA.p90; }
  double p95() const { return aToB.p95 > bToA.p95 ? aToB.p95 : bToA.p95; }
  double p99() const { return aToB.p99 > bToA.p99 ? aToB.p99 : bToA.p99; }
  double max() const { return aToB.max > bToA.max ? aToB.max : bToA.max; }  ///< Hausdorff
};

/// `count` points on `s`, uniform by area, from a fixed seed (the same surface and count
/// give the same points), plus every vertex when `withVertices`. World units.
std::vector<Vec3> sampleSurface(const EvalSurface& s, int count, uint64_t seed = 1,
                                bool withVertices = false);

/// `count` area-uniform points on `s` (the same as sampleSurface's), less those that lie
/// inside the solid `s` bounds: a point is kept when, just off its triangle on one side,
/// the generalised winding number is below 1/2. A self-intersecting mesh (a limb that
/// linear blend skinning pushes into the body) has surface inside its own solid that no
/// viewer sees and no solid has. `innerShare` (optional) receives the share left out.
std::vector<Vec3> sampleOuterSurface(const EvalSurface& s, int count, uint64_t seed = 1,
                                     double* innerShare = nullptr);

/// Distances from the points to the nearest point of `to` (exact point-to-triangle),
/// over TBB. World units. `farDistance` > 0 (world units) also counts the share of points
/// farther than it (DistanceStats::farShare).
DistanceStats pointDistances(const std::vector<Vec3>& points, const EvalSurface& to,
                             double farDistance = 0);

/// Both directions, `samplesPerSide` area-uniform points on each surface; `farDistance` as
/// for pointDistances (charmix-eval passes 3 voxels). `bOuterOnly`: b's points come from
/// its outer surface (sampleOuterSurface), for a reference mesh that intersects itself.
ChamferDistance chamferDistance(const EvalSurface& a, const EvalSurface& b,
                                int samplesPerSide = 50000, double farDistance = 0,
                                bool bOuterOnly = false);

/// The q-quantile (0..1) of `v` by nearest rank; 0 for an empty vector.
double quantile(std::vector<double> v, double q);

}  // namespace charmix
