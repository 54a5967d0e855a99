/// @file pair_fixture.h
/// @brief Two segmented characters and their correspondence in one temp folder, made
/// with the real executables (segment, correspond), for unify/pose/blend tests.
#pragma once

#include <memory>
#include <string>

#include "segment/segment.h"
#include "testkit/temp_dir.h"
#include "voxelize/voxelize.h"

namespace charmix::testing {

struct SegmentedPair {
  TempDir dir;
  std::string sourceRig, targetRig, correspondence;
};

/// Segments `sourceFile` and `targetFile` (paths under tests/data/characters) and runs
/// charmix-correspond on them, with `correspondOptions` (such as "--no-repair") if given.
/// Aborts the test binary on failure (fixture, not a test).
std::unique_ptr<SegmentedPair> makeSegmentedPair(const std::string& sourceFile,
                                                 const std::string& targetFile,
                                                 const std::string& correspondOptions = "");

/// Segments `input` into `outDir` (no preview) and voxelizes it to `outDir`/parts.vdb at
/// the default resolution.
struct Voxelized {
  SegmentResult segment;
  VoxelizeResult voxelize;
  std::string parts;
};
Voxelized segmentAndVoxelize(const std::string& input, const std::string& outDir);

/// The fox -> CesiumMan pair, made once per test binary (and removed at its exit).
SegmentedPair& foxToMan();

/// A procedural pair whose 1-to-many answer is known: source `three` (threeJointChain:
/// j0, j1, j2 up +y) against target `two` (a at 0, b at 1 with its part to y = 2.6), paired
/// j0-a and [j1, j2]-b by a hand-written correspondence. With `animate`, two has a clip
/// "Clip0" (1 s) bending b by 45 degrees about x and a by 45 degrees about z.
std::unique_ptr<SegmentedPair> makeChainAgainstSingleBone(bool animate);

}  // namespace charmix::testing
