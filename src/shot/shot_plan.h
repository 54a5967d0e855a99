/// @file shot_plan.h
/// @brief A shot as a list of steps, the one source of the stage commands: each step has
/// its outputs, its exact inputs and one command (argv). The same list is written as a
/// ninja graph and a Makefile (ninja_plan.h) for a machine and as Slurm batch scripts
/// (slurm_plan.h) for a farm, so local and farm runs execute identical commands.
///
/// Output paths are relative to the run folder (the folder `charmix-shot` runs in);
/// inputs, executables and scripts are absolute.
#pragma once

#include <string>
#include <vector>

#include "shot/shot_file.h"

namespace charmix {

struct PlanSettings {
  std::string shotPath;                ///< as given on the command line (re-plan edge)
  std::vector<std::string> overrides;  ///< --set values, kept for the re-plan edge
  std::string binDir;                  ///< absolute folder of the charmix-* executables
  /// Absolute folder of scripts/png-to-mp4 and scripts/contact-sheet; empty:
  /// binDir/../scripts (an installed layout).
  std::string scriptDir;
};

/// How a step repeats, which decides how a farm schedules it.
enum class StepKind {
  PerCharacter,  ///< once per character (segment, voxelize)
  PerPair,       ///< once per shot (correspond, unify)
  PerFrame,      ///< once per frame (pose, blend, render; baseline, grid): a farm's job array
  Assembly,      ///< after every frame it reads (MP4, contact sheet)
};

struct PlanStep {
  StepKind kind = StepKind::PerPair;
  std::string stage;  ///< segment, voxelize, correspond, unify, pose, blend, baseline, render,
                      ///< grid, video, contact-sheet
  std::string id;  ///< unique, a file-name-safe word: segment_source, pose.0003, video
  int frame = -1;  ///< PerFrame: the shot frame number
  std::vector<std::string> outputs;  ///< written by the command, first = the step's name in logs
  std::vector<std::string> inputs;   ///< files the command reads that steps or the user make
  std::vector<std::string>
      implicit;  ///< also re-run the step when these change (executables, sidecars)
  std::vector<std::string> argv;  ///< the command, argv[0] absolute
  std::string description;        ///< one line for progress output: "blend 0003 t=0.25"
};

struct ShotPlan {
  std::string shotName;
  std::string buildDir;         ///< build/<name>, relative to the run folder
  std::vector<PlanStep> steps;  ///< in an order that runs every step after its inputs' steps
  std::vector<std::string>
      frames;  ///< every frame's EXR (a compare shot: its grid PNG), in frame order
  /// The stage whose steps finish a frame (progress counts them): render, or grid in a
  /// compare shot, whose per-method EXRs are <frames folder>/<method>/.
  std::string frameStage = "render";
  std::string video;         ///< the MP4 beside the frames: <frames folder>/<name>.mp4, from
                             ///< the render steps' composites (--preview PNGs)
  std::string contactSheet;  ///< <frames folder>/contact_sheet.png
};

/// The steps of a validated shot. Pure: reads only the character files' sidecar lists
/// (a .gltf's buffers, a RigNet .obj's _rig.txt).
ShotPlan planSteps(const Shot& shot, const PlanSettings& settings);

/// A command as one POSIX shell line: words quoted only when they need it.
std::string shellCommand(const std::vector<std::string>& argv);

/// The distinct parent folders of a step's outputs (what must exist before it runs).
std::vector<std::string> outputFolders(const PlanStep& step);

/// The folder holding the running executable (/proc/self/exe), where the stages live.
std::string executableDir();

/// The scripts folder beside the executables: <bin>/../../../scripts for a build tree
/// (build/<variant>/pipeline), <bin>/../share/charmix/scripts when installed; the source
/// tree's scripts/ as a last resort. @throws ConfigError naming the places looked in.
std::string findScriptDir(const std::string& binDir);

}  // namespace charmix
