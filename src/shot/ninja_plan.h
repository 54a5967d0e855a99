/// @file ninja_plan.h
/// @brief Writes a shot's steps (shot_plan.h) as a ninja build graph and the same graph as a
/// Makefile: one edge per per-character output (segment, voxelize), per pair (correspond,
/// unify), per frame (pose, blend, render) and per assembled output (MP4, contact sheet),
/// each with its exact inputs, so `ninja -j N` renders frames in parallel, an interrupted
/// run resumes, a camera change re-renders without re-blending, and a changed t re-blends
/// only the frames whose t changed (t is on the blend edge's command line).
///
/// Run the graph from the run folder (the project root):
/// `ninja -f build/<name>/build.ninja [renders/<name>/beauty.0012.exr]`.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "shot/shot_plan.h"

namespace charmix {

struct Plan {
  ShotPlan graph;            ///< the steps every output below is written from
  std::string buildDir;      ///< build/<name>, relative to the run folder
  std::string ninjaPath;     ///< build/<name>/build.ninja
  std::string ninja;         ///< the file's text
  std::string makefilePath;  ///< build/<name>/Makefile: the same graph for GNU make >= 4.3
  std::string makefile;      ///< its text
  /// Make cannot see a changed command, so each Makefile edge also depends on a stamp file
  /// holding its command, rewritten by writePlan() only when the command changed.
  std::vector<std::pair<std::string, std::string>> commandStamps;  ///< (path, command)
  std::vector<std::string> frames;  ///< every frame's EXR, in frame order
  std::string video, contactSheet;  ///< the assembled MP4 and contact sheet
};

/// The graph text for a validated shot. Pure: touches no file.
Plan planShot(const Shot& shot, const PlanSettings& settings);

/// planShot() and writes build.ninja, the Makefile and the changed command stamps, each
/// atomically (a failed write leaves the old file).
/// @throws IoError.
Plan writePlan(const Shot& shot, const PlanSettings& settings);

}  // namespace charmix
