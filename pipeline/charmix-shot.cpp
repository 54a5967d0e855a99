// charmix-shot plan|run|submit SHOT.yaml [--set KEY=VALUE]... [-j N]
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "core/cli.h"
#include "core/errors.h"
#include "io/file_bytes.h"
#include "shot/ninja_plan.h"
#include "shot/run_timing.h"
#include "shot/shot_file.h"
#include "shot/shot_runner.h"
#include "shot/slurm_plan.h"

namespace {

int64_t nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace charmix;
  return guardedMain("charmix-shot", [&] {
    const auto t0 = std::chrono::steady_clock::now();
    // --set and --sbatch-arg repeat and -j is ninja's spelling: take them out before the
    // option table, which allows each option once.
    std::vector<std::string> overrides, sbatchArgs;
    std::vector<const char*> rest{argv[0]};
    std::string jobs;
    for (int i = 1; i < argc; ++i) {
      std::string a = argv[i];
      if (a == "--set" || a == "-j" || a == "--jobs" || a == "--sbatch-arg") {
        if (i + 1 >= argc) throw ConfigError(a + " needs a value");
        if (a == "--set")
          overrides.push_back(argv[++i]);
        else if (a == "--sbatch-arg")
          sbatchArgs.push_back(argv[++i]);
        else
          jobs = argv[++i];
      } else if (a.rfind("--set=", 0) == 0) {
        overrides.push_back(a.substr(6));
      } else if (a.rfind("--sbatch-arg=", 0) == 0) {
        sbatchArgs.push_back(a.substr(13));
      } else if (a.rfind("-j", 0) == 0 && a.size() > 2 && a[2] != '-') {
        jobs = a.substr(2);
      } else if (a.rfind("--jobs=", 0) == 0) {
        jobs = a.substr(7);
      } else {
        rest.push_back(argv[i]);
      }
    }
    CommandLine cli(
        "charmix-shot",
        "plan: reads a YAML shot (version 1) and writes build/<name>/build.ninja (and a\n"
        "Makefile), one edge per stage output, per frame and per assembled video and\n"
        "contact sheet. run: plans, runs ninja from this folder, reports frames as they\n"
        "finish and writes build/<name>/timing.md. submit: plans and submits the same\n"
        "commands as Slurm jobs (per-frame steps as one job array). Paths in the shot\n"
        "are relative to its folder; build/<name>/ and renders/<name>/ to this folder.",
        {"plan|run|submit", "SHOT.yaml"},
        {{"set", "KEY=VALUE", "", "override a shot key (render.spp=4); repeatable"},
         {"jobs", "N", "", "run: parallel jobs, also -j N (default: ninja's)"},
         {"engine", "NAME", "slurm", "submit: the scheduler (slurm)"},
         {"dry-run", "", "", "submit: print the job scripts, submit nothing"},
         {"wait", "", "", "submit: wait for the jobs and check every output"},
         {"partition", "NAME", "", "submit: Slurm partition (default: the cluster's)"},
         {"retries", "N", "2", "submit: extra attempts of a failed job's commands"},
         {"cpus-per-task", "N", "1",
          "submit: --cpus-per-task of every job, and its stages' --threads"},
         {"time", "LIMIT", "",
          "submit: --time of every job (90, 1:30:00, 2-00:00:00; default: the partition's)"},
         {"mem", "SIZE", "", "submit: --mem of every job (8G; default: the cluster's)"},
         {"account", "NAME", "", "submit: --account to charge (default: yours)"},
         {"sbatch-arg", "ARG", "",
          "submit: another #SBATCH option of every job (--qos=high); repeatable"},
         {"output-root", "DIR", "",
          "also allow the shot's output under DIR (default: only renders/ and build/)"},
         {"quiet", "", "", "print only errors"}});
    if (!cli.parse(int(rest.size()), rest.data())) return 0;
    const std::string verb = cli.positional()[0];
    if (verb != "plan" && verb != "run" && verb != "submit")
      throw ConfigError("unknown command '" + verb + "' (plan, run or submit)");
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
    if (verb != "run" && nJobs) throw ConfigError("-j applies to run, not " + verb);
    for (const char* o : {"engine", "dry-run", "wait", "partition", "retries", "cpus-per-task",
                          "time", "mem", "account"})
      if (verb != "submit" && cli.given(o))
        throw ConfigError(std::string("--") + o + " applies to submit, not " + verb);
    if (verb != "submit" && !sbatchArgs.empty())
      throw ConfigError("--sbatch-arg applies to submit, not " + verb);
    if (cli.given("engine") && cli.value("engine") != "slurm")
      throw ConfigError("--engine: '" + cli.value("engine") + "' is not a known scheduler (slurm)");
    if (cli.flag("dry-run") && cli.flag("wait"))
      throw ConfigError("--dry-run and --wait conflict: nothing is submitted to wait for");
    const bool quiet = cli.flag("quiet");

    Shot shot = loadShot(cli.positional()[1], overrides, cli.value("output-root"));
    // The clip is read now, so a shot the pose stage would refuse stops before any stage.
    checkShotClips(shot);
    // A compare shot's frames are its grids: the output pattern as PNG.
    const std::string framesAt =
        shot.compare.enabled ? shot.output.substr(0, shot.output.size() - 4) + ".png" : shot.output;
    const std::string bin = executableDir();
    PlanSettings ps{cli.positional()[1], overrides, bin, findScriptDir(bin)};

    if (verb == "submit") {
      SlurmSettings ss;
      ss.runDir = std::filesystem::current_path().string();
      ss.partition = cli.value("partition");
      ss.retries = cli.integer("retries", 0, 100);
      ss.cpusPerTask = cli.integer("cpus-per-task", 1, 4096);
      ss.time = cli.value("time");
      ss.mem = cli.value("mem");
      ss.account = cli.value("account");
      ss.extraArgs = sbatchArgs;
      const ShotPlan graph = planSteps(shot, ps);
      SlurmPlan sp = planSlurm(graph, ss);
      if (cli.flag("dry-run")) {
        for (const SlurmJob& j : sp.jobs)
          std::printf("# ==> %s <==\n%s\n", j.scriptPath.c_str(), j.script.c_str());
        std::printf("# ==> %s <==\n%s", sp.submitPath.c_str(), sp.submitScript.c_str());
        return 0;
      }
      writeSlurmPlan(sp);
      std::vector<SubmittedJob> ids = submitSlurm(sp);
      if (!quiet) {
        std::printf("submitted %s: %zu jobs (", shot.name.c_str(), ids.size());
        for (size_t i = 0; i < ids.size(); ++i)
          std::printf("%s%s %s", i ? ", " : "", ids[i].name.c_str(), ids[i].id.c_str());
        std::printf("); logs in %s\n", sp.logDir.c_str());
        std::fflush(stdout);
      }
      if (!cli.flag("wait")) return 0;
      SlurmOutcome out = waitForSlurm(sp, ids);
      if (!out.ok) {
        std::string why;
        for (const std::string& f : out.failedJobs) why += (why.empty() ? "" : "; ") + f;
        if (!out.missing.empty())
          why += (why.empty() ? "" : "; ") + std::to_string(out.missing.size()) +
                 " outputs missing, first " + out.missing[0];
        std::fprintf(stderr, "charmix-shot: error: %s: the Slurm run failed (%s); logs in %s\n",
                     shot.name.c_str(), why.c_str(), sp.logDir.c_str());
        return int(kExitInternal);
      }
      if (!quiet)
        std::printf("%s: %zu frames in %s\nvideo         %s\ncontact sheet %s\n", shot.name.c_str(),
                    graph.frames.size(), framesAt.c_str(), graph.video.c_str(),
                    graph.contactSheet.c_str());
      return 0;
    }

    Plan plan = writePlan(shot, ps);
    if (!quiet)
      std::printf("planned %s: %zu frames -> %s (ninja -f %s)\n", shot.name.c_str(),
                  plan.frames.size(), framesAt.c_str(), plan.ninjaPath.c_str());
    if (verb == "plan") return 0;
    const double planSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const int64_t since = nowNs();
    RunResult r = runPlan(plan, {nJobs, quiet});
    if (r.exitCode != 0) {
      std::fprintf(stderr, "charmix-shot: error: %s: the build failed (ninja exit %d), see above\n",
                   plan.ninjaPath.c_str(), r.exitCode);
      return int(kExitInternal);
    }
    RunTiming timing = readNinjaTiming(plan.graph, plan.buildDir + "/.ninja_log", since);
    timing.wallSeconds = r.seconds;
    timing.planSeconds = planSeconds;
    timing.jobs = nJobs;
    const std::string timingPath = plan.buildDir + "/timing.md";
    if (!r.noWork) writeFileAtomic(timingPath, timingMarkdown(plan.graph, timing));
    if (!quiet) {
      std::printf(
          "%s: %s; %zu frames in %s (%.1f s)\n", shot.name.c_str(),
          r.noWork ? "up to date" : (std::to_string(r.framesDone) + " frames rendered").c_str(),
          plan.frames.size(), framesAt.c_str(), r.seconds);
      if (!r.noWork) {
        std::printf("time by stage (job seconds, edges side by side under -j):");
        for (const StageTiming& s : timing.stages)
          std::printf(" %s %.1f", s.stage.c_str(), s.seconds);
        std::printf("; table in %s\n", timingPath.c_str());
      }
      std::printf("video         %s\ncontact sheet %s\n", plan.video.c_str(),
                  plan.contactSheet.c_str());
    }
    return 0;
  });
}
