/// @file shot_runner.h
/// @brief Runs a planned shot with ninja from the run folder and reports frames as they
/// finish (with an estimate of the time left), so `charmix-shot run` is plan + ninja.
#pragma once

#include <string>

#include "shot/ninja_plan.h"

namespace charmix {

struct RunSettings {
  int jobs = 0;        ///< ninja -j; 0: ninja's default (cores + 2)
  bool quiet = false;  ///< print only ninja's failures
};

struct RunResult {
  int exitCode = 0;     ///< ninja's
  int framesDone = 0;   ///< render edges that ran in this call
  bool noWork = false;  ///< ninja reported "no work to do"
  double seconds = 0;   ///< wall time of the ninja run
};

/// Runs `ninja -f plan.ninjaPath`. Ninja's own messages (failures, stage stderr) pass
/// through to stderr. @throws ConfigError when ninja cannot be started.
RunResult runPlan(const Plan& plan, const RunSettings& settings);

}  // namespace charmix
