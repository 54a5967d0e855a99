/// @file correspondence_image.h
/// @brief The correspondence picture of paper Figs. 4 and 8: both rest-pose characters
/// side by side, each part coloured by its pair, void parts grey, skeletons drawn on top.
#pragma once

#include <vector>

#include "core/skeleton.h"
#include "io/image_file.h"
#include "io/ply.h"

namespace charmix {

/// One character to draw: its skeleton and rest mesh in world space, and per bone the
/// colour index (a pair index; -1 for void, drawn grey).
struct ImageCharacter {
  const Skeleton* skeleton = nullptr;
  const PlyMesh* mesh = nullptr;       ///< positions, triangles, labels (bone per vertex)
  std::vector<int> boneColor;          ///< #bones
};

/// Renders both characters, each scaled to fill a `panel` × `panel` pixel panel, in a
/// three-quarter view from the front-left (world Y up). Orthographic, z-buffered.
Rgb8Image drawCorrespondence(const ImageCharacter& source, const ImageCharacter& target,
                             int panel);

}  // namespace charmix
