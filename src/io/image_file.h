/// @file image_file.h
/// @brief 8-bit RGB PNG writing (libpng).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace charmix {

struct Rgb8Image {
  int width = 0, height = 0;
  std::vector<uint8_t> pixels;  ///< width * height * 3, rows top to bottom, sRGB
};

/// Writes atomically (temporary sibling with the same extension, then rename), with a
/// `Software` text chunk naming charmix (file_bytes.h's kPngSoftwareText).
/// @throws IoError.
void writeImage8(const std::string& path, const Rgb8Image& image);

}  // namespace charmix
