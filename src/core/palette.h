/// @file palette.h
/// @brief Deterministic, well-separated colours for parts (bone indices), shared by the
/// segment preview, correspondence images and the `parts` render material.
#pragma once

#include <array>
#include <cstdint>

namespace charmix {

/// sRGB colour of part `index` (golden-ratio hue walk); grey for index < 0.
std::array<uint8_t, 3> partColor(int index);

}  // namespace charmix
