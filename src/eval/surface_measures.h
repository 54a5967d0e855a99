/// @file surface_measures.h
/// @brief Enclosed volume, area and connected components of a triangle mesh.
#pragma once

#include "eval/eval_surface.h"

namespace charmix {

/// Total triangle area, world units squared.
double surfaceArea(const EvalSurface& s);

/// Signed enclosed volume (divergence theorem), world units cubed: positive for a closed
/// outward-facing surface, negative for an inward-facing one, approximate when open.
double enclosedVolume(const EvalSurface& s);

struct SurfaceComponents {
  int total = 0;    ///< connected pieces (triangles sharing a vertex after welding)
  int solids = 0;   ///< pieces of positive enclosed volume: separate bodies
  int pockets = 0;  ///< pieces of negative volume: sealed inner cavities, inward-facing
  /// Enclosed volume of each piece, largest magnitude first (world units cubed).
  std::vector<double> volumes;
  /// Area of the pockets' triangles, world units squared (the area --drop-pockets leaves
  /// out), and its share (0..1) of the whole surface's area.
  double pocketArea = 0, pocketAreaShare = 0;
};

/// Connected components after welding vertices closer than 1e-6 of the bounding-box
/// diagonal (PLY seams split vertices that volumeToMesh would share).
SurfaceComponents surfaceComponents(const EvalSurface& s);

/// `s` without its sealed inner pockets (components of negative enclosed volume, as
/// surfaceComponents finds them): the outer surface a viewer sees. `dropped` (optional)
/// receives how many components were removed.
EvalSurface withoutPockets(const EvalSurface& s, int* dropped = nullptr);

}  // namespace charmix
