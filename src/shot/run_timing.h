/// @file run_timing.h
/// @brief Where a shot's time went: ninja's log (`build/<name>/.ninja_log`, start and end
/// of every edge in ms) grouped by stage, written as `build/<name>/timing.md`.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "shot/shot_plan.h"

namespace charmix {

struct StageTiming {
  std::string stage;   ///< segment, voxelize, ..., video, contact-sheet
  int edges = 0;       ///< edges of this stage that ran
  double seconds = 0;  ///< their summed run time (job seconds; edges overlap under -j N)
  double longest = 0;  ///< the longest edge, seconds
  double span = 0;     ///< first start to last end, seconds
};

struct RunTiming {
  double wallSeconds = 0;           ///< the whole ninja run
  double planSeconds = 0;           ///< reading and planning the shot before it
  int jobs = 0;                     ///< ninja -j (0: ninja's default)
  std::vector<StageTiming> stages;  ///< in plan order; stages with no edge run are left out
  double jobSeconds() const;        ///< sum over stages
};

/// The stages of the edges that ran in one ninja invocation: log entries whose output
/// was written at or after `sinceNs` (ns since the epoch; ninja logs output mtimes in ns).
/// A missing log gives no stages. Multi-output edges count once.
RunTiming readNinjaTiming(const ShotPlan& plan, const std::string& ninjaLog, int64_t sinceNs);

/// A Markdown table: wall time, then per stage edges, job seconds, share, mean, longest, span.
std::string timingMarkdown(const ShotPlan& plan, const RunTiming& timing);

}  // namespace charmix
