/// @file exr_file.h
/// @brief The one multi-channel EXR frame format charmix writes (and reads back for tests
/// and tools), through OpenEXR.
///
/// Channels (all width * height, rows top to bottom):
///   R G B A   half, linear, premultiplied by A; A is the character's coverage only
///   Z         float, distance from the camera centre along the ray, world units;
///             +infinity where A == 0
///   N.x N.y N.z  half, world-space unit surface normal; 0 where A == 0
///   partid    float holding an integer: the part (bone index) seen, -1 where A == 0 or
///             the surface has no labels
///   shadow    half, ground shadow-catcher: the fraction of sun and sky light the character
///             takes from the ground plane in this pixel, premultiplied by the ground's
///             coverage (composite as `rgb + (1 - A) * backdrop * (1 - shadow)`)
/// ZIP compression. Header attributes: `worldToCamera` and `worldToNDC` (OpenEXR standard
/// attributes, Imath row-vector convention, camera space left-handed: +x right, +y up,
/// +z viewing direction; NDC (0,0) top-left, (1,1) bottom-right after the divide),
/// `charmix:frame` (int), `charmix:t` (float), `charmix:source`, `charmix:target`,
/// `charmix:version` (strings), `Software`.
#pragma once

#include <string>
#include <vector>

#include "core/math.h"

namespace charmix {

struct ExrFrame {
  int width = 0, height = 0;
  std::vector<float> rgba;    ///< width * height * 4
  std::vector<float> depth;   ///< width * height (channel Z)
  std::vector<float> normal;  ///< width * height * 3 (channels N.x N.y N.z)
  std::vector<float> partId;  ///< width * height (channel partid)
  std::vector<float> shadow;  ///< width * height (channel shadow)
  Mat4 worldToCamera;         ///< column-vector convention (p_cam = M * p_world)
  Mat4 worldToNdc;            ///< column-vector, homogeneous: divide x, y by w
  int frame = 0;
  double t = 0;
  std::string source, target, version;
};

/// The channel names in the order `writeExr` lays them out.
const std::vector<std::string>& exrChannelNames();

/// Writes atomically: a temporary `.exr` sibling, renamed into place once closed.
/// @throws IoError naming `path` (exit 4); nothing is left behind on failure.
void writeExr(const std::string& path, const ExrFrame& frame);

/// Reads a frame written by writeExr. @throws InputError naming the file and the
/// missing channel.
ExrFrame readExr(const std::string& path);

}  // namespace charmix
