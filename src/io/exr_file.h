/// @file exr_file.h
/// @brief The EXR frames charmix writes (and reads back for tests and tools), through
/// OpenEXR: per frame a multi-part file holding the beauty and every pass, and a plain
/// RGBA copy of the beauty beside it. Layers, spaces, units and the Cryptomatte of the
/// parts are described in docs/exr.md.
#pragma once

#include <string>
#include <vector>

#include "core/math.h"

namespace charmix {

/// Cryptomatte ranks kept per pixel (the specification's suggested default: 3 layers).
inline constexpr int kPartRanks = 6;
/// The Cryptomatte layer of the parts (its channels are kPartLayer + "00.R" ...).
inline constexpr const char* kPartLayer = "CryptoBone";

struct ExrFrame {
  int width = 0, height = 0;
  std::vector<float> rgba;    ///< width * height * 4, linear, premultiplied by A
  std::vector<float> depth;   ///< width * height: camera-space depth (depth.Z), +inf if none
  std::vector<float> normal;  ///< width * height * 3: world-space unit normal (normal.X/Y/Z)
  std::vector<float> partId;  ///< width * height: part index of the nearest hit, -1 if none
  std::vector<float> shadow;  ///< width * height: ground shadow catcher (shadow.Y)
  /// width * height * kPartRanks * 2: (part index, coverage) by decreasing coverage;
  /// unused ranks are (-1, 0). Written as Cryptomatte ids of partNames; empty when the
  /// frame has no parts (written as id 0, coverage 0 everywhere).
  std::vector<float> partCoverage;
  /// Name of each part index (the unified bone names); a missing or empty name is
  /// written as "part<index>".
  std::vector<std::string> partNames;
  /// width * height * 3: the character's albedo (its surface colour before lighting),
  /// linear, averaged over the pixel's samples and so premultiplied by A like the beauty;
  /// written as albedo.R/G/B (zeros when empty; frames older than the layer read as zeros).
  std::vector<float> albedo;
  Mat4 worldToCamera;         ///< column-vector convention (p_cam = M * p_world)
  Mat4 worldToNdc;            ///< column-vector, homogeneous: divide x, y by w
  int frame = 0;
  double t = 0;
  std::string source, target, version;
};

/// The name under which part `index` appears in the Cryptomatte manifest.
std::string exrPartName(const ExrFrame& frame, int index);

/// The full channel names of the multi-part file, part by part in file order.
const std::vector<std::string>& exrChannelNames();

/// The plain RGBA copy written beside `path`: `NAME.exr` -> `NAME.rgba.exr`.
std::string exrRgbaPath(const std::string& path);

/// Writes `path` (multi-part: beauty and passes) and exrRgbaPath(path) (beauty only),
/// each atomically: a temporary sibling, renamed into place once closed.
/// @throws IoError naming the file (exit 4); nothing is left behind on failure.
void writeExr(const std::string& path, const ExrFrame& frame);

/// Reads a multi-part frame written by writeExr. @throws InputError naming the file and
/// the missing channel or attribute.
ExrFrame readExr(const std::string& path);

}  // namespace charmix
