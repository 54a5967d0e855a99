#include "shot/slurm_plan.h"

#include <sys/stat.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "core/errors.h"
#include "io/file_bytes.h"
#include "shot/plan_text.h"

namespace fs = std::filesystem;

namespace charmix {
namespace {

// A shell line's output (stderr merged) and its exit code.
int capture(const std::string& cmd, std::string* out) {
  out->clear();
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return 127;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out->append(buf, n);
  int status = ::pclose(p);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

std::string quote(const std::string& w) {
  return shellCommand({w});
}

// The step's command with the job's CPU count as the stage's thread cap: without it every
// stage would start a worker per core of the node while Slurm accounts for one.
std::vector<std::string> jobArgv(const PlanStep& s, int cpus) {
  std::vector<std::string> argv = s.argv;
  const std::string exe = fs::path(argv.at(0)).filename().string();
  if (exe.rfind("charmix-", 0) == 0) argv.insert(argv.end(), {"--threads", std::to_string(cpus)});
  return argv;
}

// One attempt of a step's commands, chained with && (errexit does not apply inside a
// function whose status is tested, so the chain is what stops at the first failure).
std::string stepLine(const PlanStep& s, int cpus) {
  std::vector<std::string> mk{"mkdir", "-p"};
  std::vector<std::string> dirs = outputFolders(s);
  mk.insert(mk.end(), dirs.begin(), dirs.end());
  return (dirs.empty() ? "" : shellCommand(mk) + " &&\n    ") + shellCommand(jobArgv(s, cpus));
}

// Long sbatch options the planner writes itself or that change what submitting means:
// another value would break the plan's logs, dependencies or array, replace the script,
// or keep submit.sh from reading each job's id.
const char* const kPlannedOptions[] = {
    "job-name",  "chdir", "output",   "error",   "ntasks", "cpus-per-task", "kill-on-invalid-dep",
    "partition", "time",  "mem",      "account", "array",  "dependency",    "wrap",
    "parsable",  "wait",  "test-only"};

std::string extraArgProblem(const std::string& arg) {
  if (std::string why = unplannableWord(arg); !why.empty()) return why;
  static const std::regex option("--([a-z][a-z0-9-]*)(=.*)?");
  std::smatch m;
  if (!std::regex_match(arg, m, option))
    return "expected a long sbatch option, --name or --name=value (short options: use the long "
           "name)";
  const std::string name = m[1].str();
  for (const char* planned : kPlannedOptions)
    if (name == planned) {
      const std::string own = name == "cpus-per-task" || name == "partition" || name == "time" ||
                                      name == "mem" || name == "account"
                                  ? " (use charmix-shot --" + name + ")"
                                  : "";
      return "--" + name + " is set by the planner" + own;
    }
  if (m[2].matched) return unsbatchableValue(m[2].str().substr(1));
  return "";
}

// An extra option as an #SBATCH line: the value in double quotes, like every other value.
std::string extraArgLine(const std::string& arg) {
  const auto eq = arg.find('=');
  if (eq == std::string::npos) return "#SBATCH " + arg + "\n";
  return "#SBATCH " + arg.substr(0, eq + 1) + sbatchValue(arg.substr(eq + 1)) + "\n";
}

std::string header(const std::string& jobName, const std::string& logName, const SlurmSettings& ss,
                   const std::string& extra) {
  std::ostringstream o;
  o << "#!/usr/bin/env bash\n"
    << "#SBATCH --job-name=" << sbatchValue(jobName) << "\n"
    << "#SBATCH --chdir=" << sbatchValue(ss.runDir) << "\n"
    << "#SBATCH --output=" << sbatchValue(logName) << "\n"
    << "#SBATCH --ntasks=1\n"
    << "#SBATCH --cpus-per-task=" << ss.cpusPerTask << "\n"
    << "#SBATCH --kill-on-invalid-dep=yes\n";
  if (!ss.partition.empty()) o << "#SBATCH --partition=" << sbatchValue(ss.partition) << "\n";
  if (!ss.time.empty()) o << "#SBATCH --time=" << sbatchValue(ss.time) << "\n";
  if (!ss.mem.empty()) o << "#SBATCH --mem=" << sbatchValue(ss.mem) << "\n";
  if (!ss.account.empty()) o << "#SBATCH --account=" << sbatchValue(ss.account) << "\n";
  for (const std::string& a : ss.extraArgs) o << extraArgLine(a);
  o << extra;
  return o.str();
}

// The retry loop around attempt(): up to 1 + retries tries, each logged.
std::string retryLoop(int retries, const std::string& what) {
  std::ostringstream o;
  o << "attempts=" << retries + 1 << "\n"
    << "for ((try = 1; ; try++)); do\n"
    << "  if attempt; then exit 0; fi\n"
    << "  if ((try >= attempts)); then\n"
    << "    echo \"charmix: " << what << " failed after $try attempts\" >&2\n"
    << "    exit 1\n"
    << "  fi\n"
    << "  echo \"charmix: " << what << " failed (attempt $try of $attempts); retrying\" >&2\n"
    << "done\n";
  return o.str();
}

}  // namespace

std::string slurmSettingsProblem(const SlurmSettings& ss) {
  auto shown = [](const std::string& v) { return "'" + visibleText(v) + "'"; };
  if (std::string why = unsbatchableValue(ss.partition); !why.empty()) return "--partition: " + why;
  if (ss.cpusPerTask < 1)
    return "--cpus-per-task: " + std::to_string(ss.cpusPerTask) + " is not a CPU count";
  // Slurm's time forms: minutes, minutes:seconds, hours:minutes:seconds, days-hours,
  // days-hours:minutes, days-hours:minutes:seconds; or no limit.
  static const std::regex time(
      "([0-9]+(:[0-9]+){0,2}|[0-9]+-[0-9]+(:[0-9]+){0,2}|UNLIMITED|INFINITE|unlimited|infinite)");
  if (!ss.time.empty() && !std::regex_match(ss.time, time))
    return "--time: " + shown(ss.time) +
           " is not a Slurm time (MINUTES, MM:SS, HH:MM:SS, DAYS-HH, DAYS-HH:MM, DAYS-HH:MM:SS or "
           "UNLIMITED)";
  static const std::regex mem("[0-9]+[KMGTkmgt]?");
  if (!ss.mem.empty() && !std::regex_match(ss.mem, mem))
    return "--mem: " + shown(ss.mem) +
           " is not a size (a number of megabytes, or with K, M, G or T: 8G)";
  // Account names are words in Slurm's database; anything else is a typo or worse.
  static const std::regex account("[A-Za-z0-9_][A-Za-z0-9_.-]*");
  if (!ss.account.empty() && !std::regex_match(ss.account, account))
    return "--account: " + shown(ss.account) +
           " is not an account name (letters, digits, '_', '.', '-')";
  for (const std::string& a : ss.extraArgs)
    if (std::string why = extraArgProblem(a); !why.empty())
      return "--sbatch-arg " + shown(a) + ": " + why;
  return "";
}

SlurmPlan planSlurm(const ShotPlan& g, const SlurmSettings& ss) {
  if (ss.runDir.empty() || fs::path(ss.runDir).is_relative())
    throw ConfigError("slurm: the run folder must be an absolute path, got '" +
                      visibleText(ss.runDir) + "'");
  // The run folder reaches every script's #SBATCH lines and, through --output, Slurm's
  // file-name patterns ('%' there is a pattern).
  for (const std::string& why : {unplannablePath(ss.runDir), unsbatchableValue(ss.runDir)})
    if (!why.empty()) throw ConfigError("slurm: the run folder '" + visibleText(ss.runDir) + "' " + why);
  if (std::string why = slurmSettingsProblem(ss); !why.empty()) throw ConfigError(why);
  SlurmPlan sp;
  sp.dir = g.buildDir + "/slurm";
  sp.logDir = sp.dir + "/logs";
  const std::string absLogs = (fs::path(ss.runDir) / sp.logDir).string();
  const std::string prefix = "charmix." + g.shotName + ".";

  // Which job writes each file: dependencies follow the steps' inputs.
  std::map<std::string, size_t> producer;
  std::vector<const PlanStep*> frameSteps;
  auto dependsOn = [&](const std::vector<const PlanStep*>& steps) {
    std::set<size_t> after;
    for (const PlanStep* s : steps)
      for (const auto* files : {&s->inputs, &s->implicit})
        for (const std::string& f : *files) {
          auto it = producer.find(f);
          if (it != producer.end()) after.insert(it->second);
        }
    return std::vector<size_t>(after.begin(), after.end());
  };
  auto single = [&](const PlanStep& s) {
    SlurmJob j;
    j.name = s.id;
    j.scriptPath = sp.dir + "/" + s.id + ".sh";
    j.after = dependsOn({&s});
    std::ostringstream o;
    o << header(prefix + s.id, absLogs + "/" + s.id + ".%j.out", ss, "") << "# " << s.description
      << " (planned by charmix-shot; build.ninja's command,\n# with --threads the CPUs this job "
         "asks for)\n"
      << "attempt() {\n  " << stepLine(s, ss.cpusPerTask) << "\n}\n"
      << retryLoop(ss.retries, s.id);
    j.script = o.str();
    for (const std::string& out : s.outputs) producer[out] = sp.jobs.size();
    sp.jobs.push_back(j);
  };
  auto frames = [&]() {
    if (frameSteps.empty()) return;
    std::map<int, std::vector<const PlanStep*>> byFrame;
    for (const PlanStep* s : frameSteps) byFrame[s->frame].push_back(s);
    // Dependencies of the array: jobs outside it that its steps read from.
    std::vector<const PlanStep*> all(frameSteps);
    SlurmJob j;
    j.name = "frames";
    j.scriptPath = sp.dir + "/frames.sh";
    j.after = dependsOn(all);
    j.arrayTasks = int(byFrame.size());
    const int first = byFrame.begin()->first;
    std::ostringstream o;
    o << header(prefix + "frames", absLogs + "/frames.%A_%a.out", ss,
                "#SBATCH --array=0-" + std::to_string(j.arrayTasks - 1) + "\n")
      << "# Task i renders frame " << first << "+i: pose, blend, render (planned by charmix-shot;\n"
      << "# build.ninja's commands, with --threads the CPUs this job asks for).\n"
      << "frame=$((" << first << " + SLURM_ARRAY_TASK_ID))\n"
      << "attempt() {\n  case $frame in\n";
    for (const auto& [f, steps] : byFrame) {
      o << "  " << f << ")\n";
      for (size_t i = 0; i < steps.size(); ++i)
        o << "    " << stepLine(*steps[i], ss.cpusPerTask)
          << (i + 1 < steps.size() ? " &&\n" : " ;;\n");
    }
    o << "  *) echo \"charmix: no frame $frame in this shot\" >&2; return 1 ;;\n  esac\n}\n"
      << retryLoop(ss.retries, "frame $frame");
    j.script = o.str();
    for (const PlanStep* s : frameSteps)
      for (const std::string& out : s->outputs) producer[out] = sp.jobs.size();
    sp.jobs.push_back(j);
    frameSteps.clear();
  };
  for (const PlanStep& s : g.steps) {
    for (const std::string& out : s.outputs) sp.outputs.push_back(out);
    if (s.kind == StepKind::PerFrame) {
      frameSteps.push_back(&s);
      continue;
    }
    frames();  // the array goes in before the first step after it (assembly reads its frames)
    single(s);
  }
  frames();

  std::ostringstream o;
  o << "#!/usr/bin/env bash\n"
    << "# Submits shot '" << g.shotName
    << "' (planned by charmix-shot): each job waits for the jobs\n"
    << "# that write its inputs. Prints 'job NAME ID' per job.\n"
    << "set -euo pipefail\n"
    << "cd " << quote(ss.runDir) << "\n"
    << "mkdir -p " << quote(sp.logDir) << "\n"
    << "submit() {  # submit NAME SBATCH-ARGS... SCRIPT\n"
    << "  local name=$1 id\n  shift\n"
    << "  id=$(sbatch --parsable \"$@\") || { echo \"charmix: sbatch refused job $name\" >&2; exit "
       "1; }\n"
    << "  id=${id%%;*}\n  echo \"job $name $id\"\n  eval \"job_${name//[^A-Za-z0-9_]/_}=$id\"\n}\n";
  auto var = [](const std::string& name) {
    std::string v = "job_" + name;
    for (char& c : v)
      if (!isalnum(static_cast<unsigned char>(c)) && c != '_') c = '_';
    return v;
  };
  for (const SlurmJob& j : sp.jobs) {
    o << "submit " << j.name;
    if (!j.after.empty()) {
      o << " --dependency=afterok";
      for (size_t a : j.after) o << ":$" << var(sp.jobs[a].name);
    }
    o << " " << quote(j.scriptPath) << "\n";
  }
  sp.submitPath = sp.dir + "/submit.sh";
  sp.submitScript = o.str();
  return sp;
}

void writeSlurmPlan(const SlurmPlan& sp) {
  std::error_code ec;
  fs::create_directories(sp.logDir, ec);
  if (ec) throw IoError(sp.logDir, "cannot create the folder: " + ec.message());
  auto write = [](const std::string& path, const std::string& text) {
    writeFileAtomic(path, text);
    if (::chmod(path.c_str(), 0755) != 0) throw IoError(path, "cannot make it executable");
  };
  for (const SlurmJob& j : sp.jobs) write(j.scriptPath, j.script);
  write(sp.submitPath, sp.submitScript);
}

std::vector<SubmittedJob> submitSlurm(const SlurmPlan& sp) {
  std::string out;
  if (capture("command -v sbatch", &out) != 0)
    throw ConfigError(
        "sbatch not found: install Slurm's client (Debian: slurm-client or slurm-wlm), "
        "or start a local cluster with scripts/slurm-local start");
  int rc = capture("bash " + quote(sp.submitPath), &out);
  std::vector<SubmittedJob> jobs;
  std::istringstream in(out);
  std::string line, other;
  while (std::getline(in, line)) {
    std::istringstream w(line);
    std::string word;
    SubmittedJob j;
    if (w >> word && word == "job" && w >> j.name >> j.id)
      jobs.push_back(j);
    else
      other += line + "\n";
  }
  if (rc != 0) {
    std::string why =
        other.empty() ? "no message" : other.substr(0, other.find_last_not_of('\n') + 1);
    throw ConfigError(sp.submitPath + ": submission failed after " + std::to_string(jobs.size()) +
                      " of " + std::to_string(sp.jobs.size()) + " jobs: " + why);
  }
  return jobs;
}

SlurmOutcome waitForSlurm(const SlurmPlan& sp, const std::vector<SubmittedJob>& jobs,
                          double pollSeconds) {
  std::string ids, out;
  for (const SubmittedJob& j : jobs) ids += (ids.empty() ? "" : ",") + j.id;
  SlurmOutcome res;
  while (!ids.empty()) {
    // squeue lists array tasks as ID_N; nothing listed means every job has ended.
    int rc = capture("squeue -h -o %i -j " + ids, &out);
    if (rc != 0 && out.find("Invalid job id") == std::string::npos)
      throw ConfigError("squeue failed while waiting for the shot's jobs: " + out);
    if (out.find_first_not_of(" \n") == std::string::npos || rc != 0) break;
    std::this_thread::sleep_for(std::chrono::duration<double>(pollSeconds));
  }
  for (const SubmittedJob& j : jobs) {
    // One line per job (per array task for an array); kept by slurmctld for MinJobAge.
    if (capture("scontrol -o show job " + j.id, &out) != 0) continue;
    std::istringstream in(out);
    std::string line;
    while (std::getline(in, line)) {
      auto at = line.find("JobState=");
      if (at == std::string::npos) continue;
      std::string state = line.substr(at + 9, line.find(' ', at) - at - 9);
      if (state != "COMPLETED") {
        auto task = line.find("ArrayTaskId=");
        std::string which = task == std::string::npos
                                ? ""
                                : "_" + line.substr(task + 12, line.find(' ', task) - task - 12);
        res.failedJobs.push_back(j.name + " " + j.id + which + ": " + state);
      }
    }
  }
  for (const std::string& f : sp.outputs)
    if (!fs::exists(f)) res.missing.push_back(f);
  res.ok = res.failedJobs.empty() && res.missing.empty();
  return res;
}

}  // namespace charmix
