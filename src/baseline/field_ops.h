/// @file field_ops.h
/// @brief Level-set operations on dense fields done with OpenVDB (which stays behind this
/// header): redistancing and OpenVDB's level-set morphing (tools::LevelSetMorphing).
#pragma once

#include "baseline/dense_field.h"

namespace charmix {

/// Replaces `field` by the signed distance to its zero crossing over the whole lattice
/// (OpenVDB fast sweeping), in the field's own units, negative inside. Values within
/// `keepBand` (in field units) of zero are kept as given (they are already distances).
/// A field with no zero crossing is left unchanged.
void redistance(DenseField& field, double keepBand);

struct MorphSettings {
  int halfWidth = 3;         ///< narrow band of both level sets, voxels
  double tolerance = 0.5;    ///< converged when the p95 residual is below this, voxels
  double chunk = 0.5;        ///< advection time between convergence checks
  double maxTime = 200;      ///< give up after this much advection time
  double fixedTime = -1;     ///< >= 0: advect exactly this long, ignoring t
};

struct MorphStats {
  /// Advection time the morph needs (T*): until the residual is within tolerance, or,
  /// when it stalls (a target piece the front cannot reach: the volume on the wrong side
  /// shrinks by less than 1% over 8 chunks), until that volume last shrank.
  double totalTime = 0;
  double time = 0;           ///< advected time for the requested t (t / finishT * totalTime, at most T*)
  /// The t at which advection ends and a lerp of the reached shape's signed distance into
  /// the target's takes over: the share of the symmetric-difference volume between source
  /// and target that advection covered (1 when nothing is left).
  double finishT = 1;
  size_t cflSteps = 0;       ///< CFL steps of both passes
  double residual = 0;       ///< p95 residual at totalTime, voxels
  bool converged = false;
};

/// Morphs `source` toward `target` (both signed distances on one lattice, same units) with
/// OpenVDB's LevelSetMorphing, whose speed is the target's signed distance (the front
/// moves toward the target's zero set, slowing as it arrives). t is the share of the way
/// from source to target, measured as the volume on the wrong side: for t <= finishT the
/// level set after advecting (t / finishT) T* (see MorphStats), beyond it the reached
/// shape's signed distance lerped into the target's, so t = 0 is the source and t = 1 the
/// target whether or not the front got there. The residual is, over the voxels within one
/// voxel of either zero set, the difference between the two distances. Advected values
/// beyond the narrow band read plus or minus halfWidth + 2 voxels. `target` must be a
/// signed distance over the whole lattice (it is lerped into past finishT).
DenseField morphLevelSet(const DenseField& source, const DenseField& target, double t,
                         const MorphSettings& settings, MorphStats* stats);

}  // namespace charmix
