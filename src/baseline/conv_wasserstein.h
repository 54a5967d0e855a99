/// @file conv_wasserstein.h
/// @brief Displacement interpolation by convolutional Wasserstein barycentres (Solomon et
/// al. 2015, [SdGP*15]): entropy-regularised optimal transport on the voxel lattice whose
/// Gibbs kernel is a Gaussian heat kernel applied as three 1D convolutions, iterated in the
/// log domain so that small kernels and long transport distances neither underflow nor
/// overflow.
#pragma once

#include <limits>

#include "baseline/dense_field.h"

namespace charmix {

struct WassersteinSettings {
  /// Kernel standard deviation, voxels (the entropic blur: gamma = 2 sigma^2 in squared
  /// voxels); 0: 1 voxel. At least 0.25.
  double sigma = 0;
  int maxIterations = 400;
  /// Stop when the barycentre changes by less than this in L1 (it has mass 1).
  double tolerance = 1e-5;
  /// Entropic sharpening ([SdGP*15] §5.3): keep the barycentre's entropy at most the
  /// larger of the inputs', so it does not blur as the iterations go on.
  bool sharpen = true;
  /// The sharpening's entropy bound (nats, of the mass-1 density over lattice points);
  /// NaN: the larger of the inputs' entropies ([SdGP*15]).
  double entropyBound = std::numeric_limits<double>::quiet_NaN();
};

struct WassersteinStats {
  int iterations = 0;
  double change = 0;  ///< L1 change of the last iteration
  double sigma = 0;   ///< voxels, as used
  double seconds = 0;
};

/// The Wasserstein barycentre (1 - t) mu0 + t mu1 of two densities on one lattice (values
/// >= 0, any total; each is normalised to mass 1). Returns log-density (natural log,
/// per voxel, mass 1), the same lattice. @throws ConfigError on bad densities or sigma.
DenseField wassersteinBarycentre(const DenseField& mu0, const DenseField& mu1, double t,
                                 const WassersteinSettings& settings, WassersteinStats* stats);

/// The shape interpolation built on it: each signed distance (negative inside, field
/// units) becomes an occupancy density (antialiased over a voxel), the barycentre at t is
/// computed (sharpened to the entropy bound of the volume model below, unless
/// settings.entropyBound is given) and iso-surfaced at the level enclosing volume V_t with
/// V_t^(1/3) = lerp(V0^(1/3), V1^(1/3), t) (exact for a ball scaling into a ball, whose
/// displacement interpolant is the ball of lerped radius). Returns a field negative inside
/// whose zero set is that surface (not a distance: redistance it).
DenseField convWassersteinInterpolate(const DenseField& sdf0, const DenseField& sdf1, double t,
                                      const WassersteinSettings& settings,
                                      WassersteinStats* stats);

}  // namespace charmix
