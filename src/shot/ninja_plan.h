/// @file ninja_plan.h
/// @brief Plans a shot as a ninja build graph: one edge per per-character output (segment,
/// voxelize), per pair (correspond, unify) and per frame (pose, blend, render), each with
/// its exact inputs, so `ninja -j N` renders frames in parallel, an interrupted run resumes,
/// a camera change re-renders without re-blending, and a changed t re-blends only the
/// frames whose t changed (t is on the blend edge's command line).
///
/// Paths in the graph are relative to the run folder (the project root) for outputs and
/// absolute for inputs and executables; run it from the run folder with
/// `ninja -f build/<name>/build.ninja [renders/<name>/beauty.0012.exr]`.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "shot/shot_file.h"

namespace charmix {

struct PlanSettings {
  std::string shotPath;                ///< as given on the command line (re-plan edge)
  std::vector<std::string> overrides;  ///< --set values, kept for the re-plan edge
  std::string binDir;                  ///< absolute folder of the charmix-* executables
};

struct Plan {
  std::string buildDir;    ///< build/<name>, relative to the run folder
  std::string ninjaPath;   ///< build/<name>/build.ninja
  std::string ninja;       ///< the file's text
  std::string makefilePath;  ///< build/<name>/Makefile: the same graph for GNU make >= 4.3
  std::string makefile;      ///< its text
  /// Make cannot see a changed command, so each Makefile edge also depends on a stamp file
  /// holding its command, rewritten by writePlan() only when the command changed.
  std::vector<std::pair<std::string, std::string>> commandStamps;  ///< (path, command)
  std::vector<std::string> frames;  ///< every frame's EXR, in frame order
};

/// The graph text for a validated shot. Pure: touches no file.
Plan planShot(const Shot& shot, const PlanSettings& settings);

/// planShot() and writes build.ninja, the Makefile and the changed command stamps, each
/// atomically (a failed write leaves the old file).
/// @throws IoError.
Plan writePlan(const Shot& shot, const PlanSettings& settings);

/// The folder holding the running executable (/proc/self/exe), where the stages live.
std::string executableDir();

}  // namespace charmix
