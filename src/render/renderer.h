/// @file renderer.h
/// @brief The integrator: stratified, seeded Monte Carlo of a clay or parts-coloured
/// Lambertian character under a soft sun and a sky dome (ambient occlusion falls out of
/// the sky's visibility), over a shadow-catching ground, in tiles run in parallel by TBB.
#pragma once

#include <cstdint>
#include <vector>

#include "io/exr_file.h"
#include "render/camera.h"
#include "render/render_mesh.h"
#include "render/render_options.h"

namespace charmix {

/// One rendered frame; every buffer is width * height (times channels), rows top to
/// bottom, matching the EXR channels of io/exr_file.h.
struct RenderedImage {
  int width = 0, height = 0;
  std::vector<float> rgba;    ///< linear RGB premultiplied by A; A = fraction of primary
                              ///< samples that hit the character (0 exactly off-silhouette)
  std::vector<float> depth;   ///< camera-space depth of the nearest hit sample; +inf if none
  std::vector<float> normal;  ///< world unit normal of that nearest hit; 0 if none
  std::vector<float> partId;  ///< its part label, -1 if none or unlabelled
  std::vector<float> shadow;  ///< ground shadow-catcher (see io/exr_file.h)
  /// Per pixel kPartRanks (part, coverage) pairs, largest coverage first, (-1, 0) unused:
  /// coverage is the share of the pixel's samples that hit the part.
  std::vector<float> partCoverage;
  std::vector<float> albedo;  ///< RGB: the hit samples' albedo summed over spp (premultiplied)
  uint64_t rays = 0;          ///< ray queries: primary plus one sun and one sky per hit
  uint64_t tracedRays = 0;    ///< those sent to Embree (the rest missed the mesh's box)
};

/// Renders `mesh` (validated, with normals) seen by `camera`. The result depends only on
/// the inputs and options.seed, not on the thread count or tile order.
/// @throws InputError naming the environment image when it cannot be read.
RenderedImage renderImage(const RenderMesh& mesh, const Camera& camera, const Lighting& lighting,
                          const RenderOptions& options);

}  // namespace charmix
