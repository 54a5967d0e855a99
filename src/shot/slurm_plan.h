/// @file slurm_plan.h
/// @brief Writes a shot's steps (shot_plan.h) as Slurm batch scripts and submits them:
/// each per-character, per-pair and assembly step is one job, all per-frame steps are one
/// job array (task i runs frame start+i: pose, blend, render), and every job waits with
/// `--dependency=afterok` for the jobs that write its inputs. The commands are the steps'
/// argv, the same ones ninja runs, so a farm frame equals a local frame.
///
/// Jobs run in the run folder (`--chdir`) over a shared filesystem. Each job retries its
/// commands: a wrapper loop runs them up to 1 + retries times before the job fails, and a
/// failed job cancels its dependants (`--kill-on-invalid-dep=yes`) instead of leaving them
/// pending.
#pragma once

#include <string>
#include <vector>

#include "shot/shot_plan.h"

namespace charmix {

struct SlurmSettings {
  std::string runDir;  ///< absolute folder the jobs run in (the graph's outputs are relative to it)
  std::string partition;  ///< empty: the cluster's default
  int retries = 2;        ///< extra attempts of a job's commands before the job fails
  int cpusPerTask = 1;    ///< --cpus-per-task of every job, and the --threads of its stages
  std::string time;  ///< --time of every job (Slurm's forms, e.g. 90, 1:30:00, 2-00:00:00); empty:
                     ///< the partition's
  std::string mem;   ///< --mem of every job (a size, e.g. 8G); empty: the cluster's default
  std::string account;  ///< --account to charge; empty: the user's default
  /// Further options for every job, each a long sbatch option `--name` or `--name=value`,
  /// written as `#SBATCH --name="value"`. Options the planner sets itself are refused.
  std::vector<std::string> extraArgs;
};

/// Why `settings`' partition, time, mem, account or extra arguments cannot be written into
/// an #SBATCH line (or would override what the plan depends on), or empty when they can.
/// The message names the option (`--time: ...`).
std::string slurmSettingsProblem(const SlurmSettings& settings);

struct SlurmJob {
  std::string name;           ///< step id, or "frames" for the array: names the script and the log
  std::string scriptPath;     ///< build/<name>/slurm/<job>.sh, relative to the run folder
  std::string script;         ///< its text
  std::vector<size_t> after;  ///< jobs (indices, earlier in the list) this one waits for
  int arrayTasks = 0;         ///< > 0: a job array of this many tasks
};

struct SlurmPlan {
  std::string dir;                   ///< build/<name>/slurm
  std::string logDir;                ///< build/<name>/slurm/logs (must exist before jobs start)
  std::vector<SlurmJob> jobs;        ///< in submission order
  std::string submitPath;            ///< build/<name>/slurm/submit.sh
  std::string submitScript;          ///< sbatch of every job in order, dependencies by job id
  std::vector<std::string> outputs;  ///< every file the jobs write, checked after a --wait
};

/// The scripts for a shot's steps. Pure: touches no file. Every charmix stage a job runs gets
/// `--threads` equal to the job's --cpus-per-task, so a stage uses the CPUs it asked for.
/// @throws ConfigError for settings slurmSettingsProblem() refuses (exit 2).
SlurmPlan planSlurm(const ShotPlan& plan, const SlurmSettings& settings);

/// Writes the scripts (atomically, executable) and creates the log folder. @throws IoError.
void writeSlurmPlan(const SlurmPlan& plan);

struct SubmittedJob {
  std::string name, id;
};

/// Runs submit.sh (sbatch must be on PATH, SLURM_CONF set for a non-default cluster) and
/// returns the job ids in submission order. @throws ConfigError with sbatch's message.
std::vector<SubmittedJob> submitSlurm(const SlurmPlan& plan);

struct SlurmOutcome {
  bool ok = false;
  std::vector<std::string> failedJobs;  ///< "name id: STATE" for jobs that did not complete
  std::vector<std::string> missing;     ///< outputs that are not there
};

/// Waits until none of `jobs` is queued or running (polling squeue every `pollSeconds`),
/// then reads their final states (scontrol) and checks that every output exists.
SlurmOutcome waitForSlurm(const SlurmPlan& plan, const std::vector<SubmittedJob>& jobs,
                          double pollSeconds = 2);

}  // namespace charmix
