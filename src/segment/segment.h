/// @file segment.h
/// @brief The segment stage (paper §4): load a character, label each rest vertex with its
/// bone of largest skin weight, and write `rig.json`, the labelled rest mesh (its vertex
/// colours the base colour, 8-bit sRGB; core/base_colour.h) and a preview.
#pragma once

#include <string>
#include <vector>

#include "core/character.h"

namespace charmix {

struct SegmentSettings {
  std::string input;      ///< .glb, .gltf or RigNet .obj
  std::string outputDir;  ///< created if missing
  bool force = false;     ///< replace files charmix did not write
  bool preview = true;    ///< write parts.png
  int previewSize = 512;  ///< pixels per view
};

struct SegmentResult {
  Character character;
  std::string rigPath, meshPath, previewPath;  ///< previewPath empty when not written
  /// One line each: colour the character's file asks for that could not be read (the
  /// factor colour stands in).
  std::vector<std::string> warnings;
};

/// Runs the stage. Nothing is written unless the input loads and validates; outputs are
/// written atomically, rig.json last. @throws InputError, UnsupportedError, IoError.
SegmentResult runSegment(const SegmentSettings& settings);

}  // namespace charmix
