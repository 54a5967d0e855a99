#include "shot/shot_runner.h"

#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/errors.h"

namespace charmix {

RunResult runPlan(const Plan& plan, const RunSettings& rs) {
  // ninja prints an edge's status line when it finishes if its stdout is not a terminal;
  // the marker makes those lines easy to tell from stage output.
  std::string cmd = "NINJA_STATUS='@charmix [%f/%t] ' ninja -f '" + plan.ninjaPath + "'";
  if (rs.jobs > 0) cmd += " -j " + std::to_string(rs.jobs);
  cmd += " 2>&1";
  auto t0 = std::chrono::steady_clock::now();
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) throw ConfigError("cannot start ninja (is ninja-build installed?)");
  RunResult res;
  const size_t total = plan.frames.size();
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) {
    std::string line = buf;
    if (line.find("no work to do") != std::string::npos) res.noWork = true;
    if (line.rfind("@charmix ", 0) == 0) {
      auto desc = line.find("] ");
      std::string what = desc == std::string::npos ? line : line.substr(desc + 2);
      const std::string finisher = plan.graph.frameStage + " ";
      if (what.rfind(finisher, 0) == 0) {
        ++res.framesDone;
        if (!rs.quiet) {
          double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          // frames still to go at this run's mean pace (frames already built are skipped)
          double eta = s / res.framesDone * double(total > size_t(res.framesDone) ? total - res.framesDone : 0);
          std::string frame = what.substr(finisher.size());
          while (!frame.empty() && (frame.back() == '\n' || frame.back() == '\r')) frame.pop_back();
          std::printf("frame %s done (%d this run, %zu in shot), %.1f s, ETA <= %.0f s\n", frame.c_str(),
                      res.framesDone, total, s, eta);
          std::fflush(stdout);
        }
      }
      continue;
    }
    if (line.find("no work to do") != std::string::npos && rs.quiet) continue;
    std::fputs(line.c_str(), stderr);
  }
  int status = ::pclose(p);
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 1;
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127) throw ConfigError("cannot run ninja (is ninja-build installed?)");
  return res;
}

}  // namespace charmix
