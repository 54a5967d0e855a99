// Truncated VDB files at many lengths, for every executable that reads one: the level set
// `frame.vdb` (render, eval) and the part fields `parts.vdb` (blend). OpenVDB trusts the
// sizes it reads, so a file cut short used to make charmix-render hang or crash at some
// lengths and fail cleanly at others; each length here must give exit 2 with one stderr
// line naming the file, within a per-process time bound (a hang fails the case instead of
// blocking the suite). The byte-level check behind the readers (io/vdb_file_check.h) is
// also run in process, at every length through the first grid descriptor and at every
// 1/2000 of the file beyond.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include "core/errors.h"
#include "io/vdb_file_check.h"
#include "reliability/reliability_kit.h"
#include "testkit/temp_dir.h"

namespace charmix {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

/// Lengths to cut a file of `size` bytes to: every `1/parts` of it and one byte short.
std::vector<size_t> cutLengths(size_t size, int parts) {
  std::set<size_t> cuts;
  for (int k = 0; k < parts; ++k) cuts.insert(size * k / parts);
  cuts.insert(size - 1);
  return {cuts.begin(), cuts.end()};
}

/// Runs `command` (`{D}` is a fresh copy of the base chain) once per cut of `file`
/// (relative to `{D}`) at every `1/parts` of its length, each run bounded by `timeout`
/// seconds.
void expectEveryCutRejected(const std::string& command, const std::string& file, int parts,
                            int timeout = 60) {
  TempDir tmp;
  const std::string D = tmp.file("case");
  testing::copyTree(testing::baseChain(), D);
  fs::create_directories(D + "/out");
  const std::string path = D + "/" + file, whole = testing::readText(path);
  ASSERT_GT(whole.size(), 1000u) << path;
  std::string cmd = command;
  for (size_t at; (at = cmd.find("{D}")) != std::string::npos;) cmd.replace(at, 3, D);
  int failures = 0;
  for (size_t n : cutLengths(whole.size(), parts)) {
    testing::writeText(path, whole.substr(0, n));
    testing::Run r = testing::runBounded(cmd, timeout, D);
    const bool ok = r.code == 2 && !r.err.empty() && r.err.find('\n') == r.err.size() - 1 &&
                    r.err.find(path) != std::string::npos;
    EXPECT_TRUE(ok) << file << " cut to " << n << " of " << whole.size() << " bytes: "
                    << (r.timedOut() ? "hung (killed after the time bound)"
                                     : "exit " + std::to_string(r.code))
                    << ": " << r.err;
    // Stop after a few: one hang costs the whole bound.
    if (!ok && ++failures == 3) break;
  }
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(D + "/out", ec))
    EXPECT_FALSE(e.is_regular_file()) << "left behind: " << e.path();
  EXPECT_TRUE(testing::tempLeftovers(D).empty());
}

TEST(TruncatedVdb, RenderRejectsFrameCutAtAnyLength) {
  expectEveryCutRejected(testing::exe("render") +
                             " --width 32 --height 18 --spp 1 -o {D}/out/frame.exr {D}/frame.vdb",
                         "frame.vdb", 64);
}

// charmix-eval reads the grid metadata first, then the level set as charmix-render does:
// a coarser sweep.
TEST(TruncatedVdb, EvalRejectsFrameCutAtAnyLength) {
  expectEveryCutRejected(testing::exe("eval") +
                             " --a {D}/frame.vdb --b {D}/frame.ply --samples 500 -o {D}/out/r.json",
                         "frame.vdb", 16);
}

TEST(TruncatedVdb, BlendRejectsPartsCutAtAnyLength) {
  expectEveryCutRejected(testing::exe("blend") +
                             " --pose {D}/pose.json -o {D}/out/frame.vdb --mesh {D}/out/frame.ply",
                         "src/parts.vdb", 64);
}

/// The check alone, in process: the whole file passes; every cut throws an InputError
/// naming the file.
void expectCheckRejectsCuts(const std::string& file) {
  const std::string whole = testing::readText(testing::baseChain() + "/" + file);
  TempDir tmp;
  const std::string path = tmp.file("cut.vdb");
  testing::writeText(path, whole);
  EXPECT_NO_THROW(checkVdbFile(path)) << file;
  // Every length through the header, the file metadata and the first grid descriptor,
  // then a fine stride.
  std::vector<size_t> cuts = cutLengths(whole.size(), 2000);
  for (size_t n = 0; n < std::min<size_t>(whole.size(), 512); ++n) cuts.push_back(n);
  for (size_t n : cuts) {
    testing::writeText(path, whole.substr(0, n));
    try {
      checkVdbFile(path);
      ADD_FAILURE() << file << " cut to " << n << " of " << whole.size() << " bytes passed";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), path);
    }
  }
}

TEST(TruncatedVdb, CheckRejectsFrameAndPartsCutAtAnyLength) {
  expectCheckRejectsCuts("frame.vdb");
  expectCheckRejectsCuts("src/parts.vdb");
}

/// A charmix file with one byte changed inside a grid keeps its layout; its file id
/// (the hash of its bytes) no longer matches.
TEST(TruncatedVdb, CheckRejectsChangedByteInsideGrid) {
  std::string bytes = testing::readText(testing::baseChain() + "/frame.vdb");
  TempDir tmp;
  const std::string path = tmp.file("changed.vdb");
  bytes[bytes.size() - 100] ^= 0x5a;
  testing::writeText(path, bytes);
  try {
    checkVdbFile(path);
    ADD_FAILURE() << "a changed byte passed";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
  }
}

/// A string length that a damaged file gives as 4 GB is refused against the file's size,
/// naming the descriptor: the first grid's name, after the 57-byte header, the file
/// metadata's entry count (none in a frame) and the grid count.
TEST(TruncatedVdb, CheckRejectsAHugeStringLengthNamingTheDescriptor) {
  std::string bytes = testing::readText(testing::baseChain() + "/frame.vdb");
  ASSERT_GT(bytes.size(), 69u);
  ASSERT_EQ(bytes.substr(57, 4), std::string(4, '\0')) << "the frame has file metadata";
  const unsigned char huge[4] = {0xf0, 0xff, 0xff, 0xff};
  bytes.replace(65, 4, reinterpret_cast<const char*>(huge), 4);
  TempDir tmp;
  const std::string path = tmp.file("huge.vdb");
  testing::writeText(path, bytes);
  try {
    checkVdbFile(path);
    ADD_FAILURE() << "a 4 GB string length passed";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("grid descriptor 0"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace charmix
