// Runs the tiny shot through every stage by ninja: the CI check that the planned graph is
// complete (every frame's EXR appears, carrying its t) and exact (a second ninja does nothing).
#include <gtest/gtest.h>

#include <filesystem>

#include "io/exr_file.h"
#include "shot/t_curve.h"
#include "testkit/temp_dir.h"

namespace charmix {
namespace {

using testing::runCommand;
using testing::TempDir;
using testing::writeText;

const std::string kBin = CHARMIX_BIN_DIR;
const std::string kChars = std::string(CHARMIX_TEST_DATA) + "/characters";

std::string tinyShot() {
  return "version: 1\nname: tiny\n"
         "source: " + kChars + "/cesium_man/CesiumMan.glb\n"
         "target: " + kChars + "/quaternius_knight/KnightCharacter.gltf\n"
         "animation: {clip: 'source:#0'}\n"
         "frames: {start: 0, end: 2}\n"
         "t: {keys: [[0, 0.0, linear], [2, 1.0]]}\n"
         "voxel: {resolution: 48}\n"
         "render: {width: 160, height: 90, spp: 4, material: parts}\n";
}

TEST(ShotEndToEnd, TinyShotRendersEveryFrameAndASecondNinjaDoesNothing) {
  TempDir dir;
  writeText(dir.file("tiny.yaml"), tinyShot());
  std::string out, err;
  int rc = runCommand("cd '" + dir.path() + "' && '" + kBin + "/charmix-shot' run tiny.yaml -j 2", &out, &err);
  ASSERT_EQ(rc, 0) << out << err;
  EXPECT_NE(out.find("3 frames rendered"), std::string::npos) << out;

  const double expectedT[3] = {0.0, 0.5, 1.0};
  for (int f = 0; f < 3; ++f) {
    std::string exr = dir.file("renders/tiny/beauty.000" + std::to_string(f) + ".exr");
    ASSERT_TRUE(std::filesystem::exists(exr)) << exr;
    ExrFrame fr = readExr(exr);
    EXPECT_EQ(fr.width, 160);
    EXPECT_EQ(fr.height, 90);
    EXPECT_EQ(fr.frame, f);
    EXPECT_NEAR(fr.t, expectedT[f], 1e-3);  // the header's t follows the curve
    double coverage = 0;
    for (size_t i = 3; i < fr.rgba.size(); i += 4) coverage += fr.rgba[i];
    EXPECT_GT(coverage, 50) << "frame " << f << " shows no character";
  }
  // Per-stage outputs stay under build/<name>/.
  EXPECT_TRUE(std::filesystem::exists(dir.file("build/tiny/unified.json")));
  EXPECT_TRUE(std::filesystem::exists(dir.file("build/tiny/frames/blend.0001.ply")));

  rc = runCommand("cd '" + dir.path() + "' && ninja -f build/tiny/build.ninja", &out, &err);
  ASSERT_EQ(rc, 0) << out << err;
  EXPECT_NE(out.find("ninja: no work to do."), std::string::npos) << out;
  // The Makefile plans the same graph: after ninja built it, make finds it up to date too.
  rc = runCommand("cd '" + dir.path() + "' && make -q -f build/tiny/Makefile", &out, &err);
  EXPECT_EQ(rc, 0) << out << err;

  // A camera change re-renders every frame but re-blends none.
  rc = runCommand("(cd '" + dir.path() + "' && '" + kBin + "/charmix-shot' plan tiny.yaml --quiet"
                  " --set 'camera={azimuth: 90}' && ninja -f build/tiny/build.ninja -n)", &out, &err);
  ASSERT_EQ(rc, 0) << out << err;
  EXPECT_NE(out.find("render 0002"), std::string::npos) << out;
  EXPECT_EQ(out.find("blend "), std::string::npos) << out;
  EXPECT_EQ(out.find("pose "), std::string::npos) << out;
  rc = runCommand("cd '" + dir.path() + "' && make -q -f build/tiny/Makefile", &out, &err);
  EXPECT_EQ(rc, 1) << "make should see the changed render commands through their stamps";
}

TEST(ShotEndToEnd, BadShotExitsTwoWithOneLineNamingFileKeyAndLine) {
  TempDir dir;
  writeText(dir.file("bad.yaml"), tinyShot() + "render_size: 5\n");
  std::string out, err;
  int rc = runCommand("cd '" + dir.path() + "' && '" + kBin + "/charmix-shot' plan bad.yaml", &out, &err);
  EXPECT_EQ(rc, 2);
  EXPECT_EQ(err.find('\n'), err.size() - 1) << err;
  EXPECT_NE(err.find("charmix-shot: error: bad.yaml: render_size (line 10): unknown key"), std::string::npos) << err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("build/tiny/build.ninja")));  // nothing half-planned

  rc = runCommand("cd '" + dir.path() + "' && '" + kBin + "/charmix-shot' plan bad.yaml -j 2", &out, &err);
  EXPECT_EQ(rc, 2) << err;
}

}  // namespace
}  // namespace charmix
