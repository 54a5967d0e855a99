/// @file shot_file.h
/// @brief A shot: two characters, a correspondence, a clip, a frame range, a curve for t, a
/// camera and render settings, read from a `version: 1` YAML file with strict validation.
///
/// Every error is an InputError reading "SHOT.yaml: key.path (line N): problem" (or
/// "(from --set)" for an override), so a user can find the mistake. Unknown keys are errors.
/// Input paths in the file are relative to the shot file's folder; outputs
/// (`build/<name>/`, `renders/<name>/`) are relative to the folder the planner runs in.
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include "shot/t_curve.h"

namespace charmix {

struct ShotCamera {
  enum Kind { Auto, Turntable, Fixed } kind = Auto;
  int turntableFrames = 0;            ///< frames per revolution (Turntable)
  double azimuth = 35, elevation = 12;  ///< degrees (Auto, Turntable)
  std::array<double, 3> position{}, lookAt{};  ///< world, metres as given (Fixed)
  double fov = 30;                    ///< vertical, degrees (Fixed)
};

/// A comparison shot (`compare:`): the same characters and t sequence through charmix and
/// rig-oblivious baselines (charmix-baseline), rendered with one camera and assembled into
/// one labelled grid per frame. The baselines morph rest shapes, so a compare shot is a
/// rest-pose shot: it takes no animation.clip.
struct ShotCompare {
  bool enabled = false;
  /// Grid order, row-major: charmix, sdf-lerp, levelset-morph, conv-wasserstein; unique.
  std::vector<std::string> methods;
  bool row = false;            ///< layout: one row; else a grid of ceil(sqrt(n)) columns
  bool labels = true;          ///< each cell carries its method name and t
  int resolution = 0;          ///< baseline lattice points per rest height; 0: each method's default
  double sigma = 0;            ///< conv-wasserstein kernel, voxels; 0: the method's default
  int iterations = 0;          ///< conv-wasserstein Sinkhorn iterations at most; 0: the default
  /// Columns of the grid image.
  int columns() const;
  bool has(const std::string& method) const;
};

struct Shot {
  std::string file;        ///< the shot file as given
  std::string name;        ///< [A-Za-z0-9_.-]+: names build/<name>/ and renders/<name>/
  std::string source, target;  ///< character files, absolute
  std::string correspondence;  ///< absolute path of a correspondence.json; empty: auto
  std::string edits;           ///< absolute path of an edits file; empty: none
  bool repair = true;  ///< false: charmix-correspond --no-repair (automatic correspondence only)
  // animation
  std::string clip;        ///< stage spec (source:NAME|#N, target:..., rig:/abs/FILE.glb[:NAME]); empty: rest pose
  std::string clipFile;    ///< the rig: clip's file (absolute), an input of every pose edge
  bool loop = true;
  double fps = 30;         ///< frames per second of the shot
  std::string rootMotion = "keep";
  int poseFrame = -1;      ///< >= 0: every frame holds the clip's pose at this frame (a turntable of one pose)
  int frameStart = 0, frameEnd = 0;  ///< inclusive
  TCurve t;
  int voxelResolution = 128;  ///< voxels across a character's largest rest extent
  std::string blendMode = "revoxelize";
  double blendVoxelSize = 0;  ///< world units; 0: the blend stage's default
  ShotCamera camera;
  int width = 960, height = 540, spp = 16;
  std::string material = "parts";
  bool preview = false;       ///< also write beauty.####.png beside each EXR
  std::string output;         ///< EXR pattern with a run of '#', relative to the run folder
  ShotCompare compare;
  /// Where the keys that checkShotClips() may name were given, by key path
  /// (animation.clip, animation.hold_frame, frames.end): " (line N)" or " (from --set)".
  std::map<std::string, std::string> keyAt;

  /// The output path of one frame: the '#' run replaced by the zero-padded frame number.
  std::string framePath(int frame, const std::string& extension = ".exr") const;
  /// A compare shot's render of one method: framePath() moved into a folder named after the
  /// method beside it (renders/<name>/sdf-lerp/beauty.0003.exr).
  std::string methodFramePath(const std::string& method, int frame) const;
};

/// Reads and validates a shot. `overrides` are "key.path=VALUE" strings (--set), VALUE read
/// as YAML and validated like the file. The frames (and the video and contact sheet beside
/// them) must stay under the run folder's renders/ or build/, or under `outputRoot` (a
/// folder the user named, absolute or relative to the run folder). Every path and clip must
/// be one the plan's back ends can carry (plan_text.h). @throws InputError (exit 2) naming
/// the file, key path and line.
Shot loadShot(const std::string& path, const std::vector<std::string>& overrides = {},
              const std::string& outputRoot = "");

/// Reads the clip the shot names (animation.clip) from its character or rig file with the
/// project's glTF reader, as the pose stage will: refuses a clip the file does not have, a
/// clip of a character without clips, and without `loop` a frame past the clip's end, so
/// the mistake is caught before any stage runs. A shot without a clip passes untouched.
/// @throws InputError (exit 2) naming the shot file, the key and its line; or the
/// character file's own error when it cannot be read.
void checkShotClips(const Shot& shot);

/// Why `output` (a frame pattern, relative to the run folder or absolute) would be written
/// outside renders/, build/ and `outputRoot` (empty: none), or empty when it stays inside.
/// Lexical: `..` is resolved against the path itself, symbolic links are followed as the
/// user laid them out.
std::string outsideOutputRoots(const std::string& output, const std::string& outputRoot);

}  // namespace charmix
