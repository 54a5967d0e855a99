/// @file reliability_kit.h
/// @brief Shared helpers of the reliability tests: a base folder holding every stage file
/// of a small procedural pair (made once per test binary with the real executables), file
/// mutations, and a bounded run of an executable.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "testkit/procedural_gltf.h"

namespace charmix::testing {

/// The executables' folder and the bundled data.
std::string binDir();
std::string exe(const std::string& stage);  ///< binDir()/charmix-STAGE

/// One bounded run: `timeout` seconds, then SIGKILL. `code` is the exit code, or 128+N
/// when a signal ended it (124 for the timeout).
struct Run {
  int code = -1;
  std::string out, err;
  /// Wall time and peak resident memory of the command (GNU time), -1 when not measured.
  double seconds = -1, peakMegabytes = -1;
  bool timedOut() const { return code == 124 || code == 137; }
  bool signalled() const { return code > 128; }
};
/// With `cwd`, runs there.
Run runBounded(const std::string& commandLine, int timeoutSeconds = 120, const std::string& cwd = "");

/// Files of `dir` (recursively) whose names mark them as a writer's temporary
/// (".NAME.tmpPID-N.EXT").
std::vector<std::string> tempLeftovers(const std::string& dir);

/// Every stage file of the chain source -> target, t = 0.5 at rest pose: `dir`/src and
/// `dir`/dst (segment + voxelize at resolution 32), corr.json, unified.json, pose.json,
/// frame.vdb, frame.ply and frame.exr (a 32x18 render). Returns false (with the failing
/// stage's stderr in `*why`) when a stage fails.
bool makeChain(const std::string& dir, const ProcCharacter& source, const ProcCharacter& target,
               std::string* why, int resolution = 32);

/// The folder made once per binary by makeChain(threeJointChain, branchingBiped).
const std::string& baseChain();

/// `bytes` with the value of an EXR header's `capDate` attribute (the write time, which
/// OpenImageIO's EXR writer always adds) blanked; any other file unchanged.
std::string withoutCapDate(std::string bytes);

/// Copies a folder tree.
void copyTree(const std::string& from, const std::string& to);

// Mutations: each asserts that it changed something.
void truncateFile(const std::string& path, double keepFraction);
void replaceFirst(const std::string& path, const std::string& from, const std::string& to);
void randomBytes(const std::string& path, size_t n, unsigned seed);

/// A chain of `n` joints up +Y, total height `height`, one box part per joint.
ProcCharacter jointChain(int n, double height);
/// `c` scaled by `s` about the origin (joint translations, parts).
ProcCharacter scaled(ProcCharacter c, double s);

}  // namespace charmix::testing
