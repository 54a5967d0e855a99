/// @file render_stage.h
/// @brief The render stage (charmix-render): load a level set or mesh, place the camera,
/// render, write the multi-channel EXR (io/exr_file.h) and optionally an sRGB preview.
#pragma once

#include <string>

#include "core/math.h"
#include "render/render_options.h"

namespace charmix {

struct CameraSpec {
  enum class Mode { Auto, Pinhole, Turntable } mode = Mode::Auto;
  Vec3 position{0, 0, 5};  ///< pinhole: world units
  Vec3 lookAt{0, 0, 0};    ///< pinhole: world point at the image centre
  Vec3 up{0, 1, 0};
  double fov = 30;         ///< vertical, degrees
  double azimuth = 35;     ///< auto/turntable start: degrees about +Y from the front (+Z)
  double elevation = 12;   ///< auto/turntable: degrees above the horizon
  double margin = 1.15;    ///< auto/turntable: framing slack, >= 1
  int frames = 48;         ///< turntable: frames per revolution
};

struct RenderSettings {
  std::string input;    ///< .vdb level set or .ply mesh
  std::string output;   ///< .exr; a run of '#' is replaced by the zero-padded frame number
  std::string preview;  ///< optional .png: the frame composited over a backdrop, sRGB
  std::string report;   ///< optional .json: inputs, settings, timings and counts
  std::string bones;    ///< optional unified.json or rig.json naming the input's part labels
  CameraSpec camera;
  Lighting lighting;
  RenderOptions options;
  int frame = 0;        ///< written to the header; drives the turntable angle
  double t = 0;         ///< header metadata: the interpolation step of this frame
  std::string source, target;  ///< header metadata: the characters' names
  bool force = false;   ///< replace outputs charmix did not write
};

struct RenderResult {
  std::string outputPath, previewPath;
  int triangles = 0;
  double seconds = 0;  ///< rendering only (BVH build included), not loading or writing
  uint64_t rays = 0;
  /// Set when the frame shows less than asked (material albedo on a mesh without colours,
  /// which renders clay).
  std::string warning;
};

/// `pattern` with its last run of '#' replaced by `frame`, zero-padded to the run's length.
std::string expandFramePattern(const std::string& pattern, int frame);

/// Checks the settings before any work, the frame's pixels and samples against
/// core/frame_budget.h before anything is allocated. @throws ConfigError naming the setting.
void validateSettings(const RenderSettings& settings);

/// Runs the stage. Fails before rendering when the output folder is not writable; writes
/// nothing unless the whole frame rendered. @throws InputError (bad input, exit 2),
/// ConfigError (exit 2), IoError (exit 4).
RenderResult runRender(const RenderSettings& settings);

}  // namespace charmix
