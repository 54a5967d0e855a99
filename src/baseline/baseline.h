/// @file baseline.h
/// @brief Rig-oblivious baselines for the comparison of the paper's §8 (Figs. 7-9): the
/// same two characters interpolated without their rigs, each written like a blended frame
/// (grid `surface` level set + mesh) so charmix-render and charmix-eval read them alike.
///
/// Every method starts from each character's whole-body signed distance (the union of its
/// parts.vdb fields, whole_character.h) on one common lattice in normalised coordinates
/// (DESIGN.md: q = (x - root head) / rest height), so a centimetre fox and a metre man
/// overlap at the root. The result at t is placed back in the world at the lerped root
/// and height, so t = 0 lands on the source and t = 1 on the target.
///   - `sdf-lerp`: (1 - t) phi_s + t phi_d, both redistanced over the whole lattice.
///   - `levelset-morph`: OpenVDB's LevelSetMorphing of phi_s toward phi_d, t taken along
///     the way as a share of the volume on the wrong side; where the front stalls, a lerp
///     into phi_d finishes the way (field_ops.h).
///   - `conv-wasserstein`: the convolutional Wasserstein barycentre of the two occupancy
///     densities, iso-surfaced (conv_wasserstein.h).
///   - `reference`: the source alone at its own voxel size, in the world: the surface
///     every method is measured against.
#pragma once

#include <string>

namespace charmix {

struct BaselineSettings {
  std::string method;            ///< sdf-lerp, levelset-morph, conv-wasserstein, reference
  std::string source, target;    ///< character files or segment outputs
  double t = 0;                  ///< in [0, 1]
  std::string outputPath;        ///< level set .vdb (grid `surface`)
  std::string meshPath;          ///< optional .ply
  std::string reportPath;        ///< optional JSON report (charmix.baseline-report/1)
  int resolution = 0;            ///< lattice points per rest height; 0: method default
  int voxelizeResolution = 128;  ///< for character files that are voxelized here
  double sigma = 0;              ///< conv-wasserstein kernel, voxels; 0: automatic
  int iterations = 400;          ///< conv-wasserstein Sinkhorn iterations at most
  bool force = false;
};

struct BaselineResult {
  double t = 0;
  double voxelSize = 0;          ///< world units, of the written level set
  double latticeSpacing = 0;     ///< normalised units
  int lattice[3] = {0, 0, 0};
  double loadSeconds = 0, methodSeconds = 0, seconds = 0;
  int iterations = 0;            ///< Sinkhorn iterations, or morph CFL steps
  double morphTotalTime = 0, morphTime = 0, morphResidual = 0;  ///< levelset-morph
  bool morphConverged = false;
  double morphFinishT = 1;       ///< levelset-morph: where advection hands over to the finishing lerp
  double sigma = 0;              ///< conv-wasserstein kernel used, voxels
  size_t bandVoxels = 0, meshTriangles = 0;
};

/// Default lattice resolution of a method (64 for conv-wasserstein, 96 otherwise).
int defaultResolution(const std::string& method);

/// @throws InputError, UnsupportedError, ConfigError, IoError.
BaselineResult runBaseline(const BaselineSettings& settings);

}  // namespace charmix
