// Determinism: the same inputs give bit-identical files across runs and across 1 and 2
// worker threads (--threads), for the part fields (voxelize), the blended level set and
// mesh (blend) and the rendered EXR (render). OpenVDB's random file UUID is replaced by
// one derived from the file's bytes (io/vdb_file_id.h), so whole VDB files compare equal.
// EXR files compare equal byte for byte except the `capDate` header attribute (the write
// time, which OpenImageIO's EXR writer always adds); its value is blanked before comparing.
#include <gtest/gtest.h>

#include <filesystem>

#include "reliability/reliability_kit.h"
#include "testkit/temp_dir.h"

namespace charmix {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;


std::string withOut(std::string c, const std::string& out) {
  for (size_t at; (at = c.find("{OUT}")) != std::string::npos;) c.replace(at, 5, out);
  return c;
}

void expectBitIdentical(const std::string& name, const std::string& command,
                        const std::vector<std::string>& extensions) {
  TempDir d;
  const std::vector<std::pair<std::string, int>> runs = {{"t1", 1}, {"t2", 2}, {"t2b", 2}};
  for (const auto& [tag, threads] : runs) {
    testing::Run r = testing::runBounded(
        withOut(command, d.file(tag)) + " --threads " + std::to_string(threads) + " --quiet", 300);
    ASSERT_EQ(r.code, 0) << name << " " << tag << ": " << r.err;
  }
  for (const std::string& ext : extensions) {
    const std::string a = testing::withoutCapDate(testing::readText(d.file("t1" + ext))),
                      b = testing::withoutCapDate(testing::readText(d.file("t2" + ext))),
                      c = testing::withoutCapDate(testing::readText(d.file("t2b" + ext)));
    ASSERT_FALSE(a.empty()) << name << ext;
    EXPECT_TRUE(a == b) << name << ext << ": 1 and 2 threads differ";
    EXPECT_TRUE(b == c) << name << ext << ": two runs with 2 threads differ";
  }
}

TEST(Determinism, VoxelizeIsBitIdenticalAcrossThreadsAndRuns) {
  const std::string& base = testing::baseChain();
  expectBitIdentical("voxelize",
                     testing::exe("voxelize") + " " + base + "/dst/rig.json -o {OUT}.vdb --resolution 96",
                     {".vdb"});
}

TEST(Determinism, BlendIsBitIdenticalAcrossThreadsAndRuns) {
  const std::string& base = testing::baseChain();
  expectBitIdentical("blend",
                     testing::exe("blend") + " --pose " + base + "/pose.json -o {OUT}.vdb --mesh {OUT}.ply",
                     {".vdb", ".ply"});
}

TEST(Determinism, RenderIsBitIdenticalAcrossThreadsAndRuns) {
  const std::string& base = testing::baseChain();
  expectBitIdentical("render",
                     testing::exe("render") + " " + base +
                         "/frame.vdb -o {OUT}.exr --width 96 --height 54 --spp 4",
                     {".exr"});
}

}  // namespace
}  // namespace charmix
