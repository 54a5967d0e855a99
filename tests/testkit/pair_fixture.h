/// @file pair_fixture.h
/// @brief Two segmented characters and their correspondence in one temp folder, made
/// with the real executables (segment, correspond), for unify/pose/blend tests.
#pragma once

#include <string>

#include "testkit/temp_dir.h"

namespace charmix::testing {

struct SegmentedPair {
  TempDir dir;
  std::string sourceRig, targetRig, correspondence;
};

/// Segments `sourceFile` and `targetFile` (paths under tests/data/characters) and runs
/// charmix-correspond on them. Aborts the test binary on failure (fixture, not a test).
SegmentedPair* makeSegmentedPair(const std::string& sourceFile, const std::string& targetFile);

}  // namespace charmix::testing
