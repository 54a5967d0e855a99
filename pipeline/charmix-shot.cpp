// charmix-shot plan|run SHOT.yaml [--set KEY=VALUE]... [-j N]
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "core/cli.h"
#include "core/errors.h"
#include "shot/ninja_plan.h"
#include "shot/shot_file.h"
#include "shot/shot_runner.h"

int main(int argc, char** argv) {
  using namespace charmix;
  return guardedMain("charmix-shot", [&] {
    // --set repeats and -j is ninja's spelling: take both out before the option table,
    // which allows each option once.
    std::vector<std::string> overrides;
    std::vector<const char*> rest{argv[0]};
    std::string jobs;
    for (int i = 1; i < argc; ++i) {
      std::string a = argv[i];
      if (a == "--set" || a == "-j" || a == "--jobs") {
        if (i + 1 >= argc) throw ConfigError(a + " needs a value");
        (a == "--set" ? overrides.push_back(argv[++i]) : (void)(jobs = argv[++i]));
      } else if (a.rfind("--set=", 0) == 0) {
        overrides.push_back(a.substr(6));
      } else if (a.rfind("-j", 0) == 0 && a.size() > 2 && a[2] != '-') {
        jobs = a.substr(2);
      } else if (a.rfind("--jobs=", 0) == 0) {
        jobs = a.substr(7);
      } else {
        rest.push_back(argv[i]);
      }
    }
    CommandLine cli("charmix-shot",
                    "plan: reads a YAML shot (version 1) and writes build/<name>/build.ninja, one\n"
                    "edge per stage output and per frame. run: plans, then runs ninja from this\n"
                    "folder and reports frames as they finish. Paths in the shot are relative to\n"
                    "its folder; build/<name>/ and renders/<name>/ to the current folder.",
                    {"plan|run", "SHOT.yaml"},
                    {{"set", "KEY=VALUE", "", "override a shot key (render.spp=4); repeatable"},
                     {"jobs", "N", "", "run: parallel jobs, also -j N (default: ninja's)"},
                     {"quiet", "", "", "print only errors"}});
    if (!cli.parse(int(rest.size()), rest.data())) return 0;
    const std::string verb = cli.positional()[0];
    if (verb != "plan" && verb != "run") throw ConfigError("unknown command '" + verb + "' (plan or run)");
    int nJobs = 0;
    if (!jobs.empty()) {
      size_t used = 0;
      try {
        nJobs = std::stoi(jobs, &used);
      } catch (...) {
        used = 0;
      }
      if (used == 0 || used != jobs.size() || nJobs < 1 || nJobs > 1024)
        throw ConfigError("-j: '" + jobs + "' is not a job count 1-1024");
    }
    if (verb == "plan" && nJobs) throw ConfigError("-j applies to run, not plan");
    const bool quiet = cli.flag("quiet");

    Shot shot = loadShot(cli.positional()[1], overrides);
    PlanSettings ps{cli.positional()[1], overrides, executableDir()};
    Plan plan = writePlan(shot, ps);
    if (!quiet)
      std::printf("planned %s: %zu frames -> %s (ninja -f %s)\n", shot.name.c_str(), plan.frames.size(),
                  shot.output.c_str(), plan.ninjaPath.c_str());
    if (verb == "plan") return 0;
    RunResult r = runPlan(plan, {nJobs, quiet});
    if (r.exitCode != 0) {
      std::fprintf(stderr, "charmix-shot: error: %s: the build failed (ninja exit %d), see above\n",
                   plan.ninjaPath.c_str(), r.exitCode);
      return int(kExitInternal);
    }
    if (!quiet)
      std::printf("%s: %s; %zu frames in %s (%.1f s)\n", shot.name.c_str(),
                  r.noWork ? "up to date" : (std::to_string(r.framesDone) + " frames rendered").c_str(),
                  plan.frames.size(), shot.output.c_str(), r.seconds);
    return 0;
  });
}
