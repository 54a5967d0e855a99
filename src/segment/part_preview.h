/// @file part_preview.h
/// @brief A quick picture of a segmented rest pose: front (+Z) and side (+X) orthographic
/// views, each triangle flat-shaded in its part's colour (core/palette.h).
#pragma once

#include "core/character.h"
#include "io/image_file.h"

namespace charmix {

/// Renders both views side by side, each `viewSize` pixels square.
Rgb8Image renderPartPreview(const Character& character, int viewSize);

}  // namespace charmix
