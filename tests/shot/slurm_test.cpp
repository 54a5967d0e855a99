// A tiny shot rendered through a real single-node Slurm cluster (scripts/slurm-local: munged,
// slurmctld and slurmd on this machine) must give the frames a local ninja run gives.
// Where the cluster cannot start, the test fails with the script's reason.
#include <gtest/gtest.h>

#include <filesystem>

#include "io/exr_file.h"
#include "testkit/temp_dir.h"

namespace charmix {
namespace {

using testing::runCommand;
using testing::TempDir;
using testing::writeText;

const std::string kBin = CHARMIX_BIN_DIR;
const std::string kRepo = std::string(CHARMIX_TEST_DATA) + "/../..";
const std::string kChars = std::string(CHARMIX_TEST_DATA) + "/characters";

std::string shot() {
  return "version: 1\nname: farm\n"
         "source: " +
         kChars +
         "/cesium_man/CesiumMan.glb\n"
         "target: " +
         kChars +
         "/quaternius_knight/KnightCharacter.gltf\n"
         "animation: {clip: 'source:#0'}\n"
         "frames: {start: 0, end: 2}\n"
         "t: {keys: [[0, 0.0, linear], [2, 1.0]]}\n"
         "voxel: {resolution: 32}\n"
         "render: {width: 96, height: 54, spp: 2, material: parts}\n";
}

TEST(ShotSlurm, TinyShotThroughSlurmGivesTheNinjaRunsFrames) {
  const std::string slurmLocal = "'" + kRepo + "/scripts/slurm-local'";
  std::string out, err;
  int rc = runCommand(slurmLocal + " start", &out, &err);
  ASSERT_EQ(rc, 0) << "a local Slurm cluster could not start, so the shot cannot be submitted "
                      "(scripts/slurm-local start, exit "
                   << rc << "; 3 = Slurm or munge not installed):\n"
                   << err << out;
  const bool startedHere = out.find("slurm-local: started") != std::string::npos;
  const std::string env = "eval \"$(" + slurmLocal + " env)\" && ";

  TempDir local, farm;
  writeText(local.file("farm.yaml"), shot());
  writeText(farm.file("farm.yaml"), shot());
  rc = runCommand(
      "cd '" + local.path() + "' && '" + kBin + "/charmix-shot' run farm.yaml -j 2 --quiet", &out,
      &err);
  ASSERT_EQ(rc, 0) << out << err;

  // --dry-run prints every script and submits nothing.
  rc = runCommand(
      env + "cd '" + farm.path() + "' && '" + kBin + "/charmix-shot' submit farm.yaml --dry-run",
      &out, &err);
  ASSERT_EQ(rc, 0) << err;
  for (const char* s :
       {"# ==> build/farm/slurm/segment_source.sh <==", "# ==> build/farm/slurm/frames.sh <==",
        "#SBATCH --array=0-2", "# ==> build/farm/slurm/submit.sh <=="})
    EXPECT_NE(out.find(s), std::string::npos) << s;
  EXPECT_FALSE(std::filesystem::exists(farm.file("build/farm/slurm/submit.sh")));

  // The resource options reach sbatch as the scheduler reads them: a time limit, memory
  // and a comment full of shell syntax, kept whole.
  rc = runCommand(env + "cd '" + farm.path() + "' && timeout 480 '" + kBin +
                      "/charmix-shot' submit farm.yaml --engine slurm --wait --time 20 --mem 300M "
                      "--sbatch-arg '--comment=tiny; $(touch PWNED) `x` #1'",
                  &out, &err);
  ASSERT_EQ(rc, 0) << out << err;
  EXPECT_NE(out.find("submitted farm: 9 jobs"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(farm.file("PWNED")));
  const size_t id = out.find("segment_source ");
  ASSERT_NE(id, std::string::npos) << out;
  const std::string firstId = out.substr(id + 15, out.find_first_of(",)", id) - id - 15);
  std::string job;
  rc = runCommand(env + "scontrol -o show job " + firstId, &job, &err);
  ASSERT_EQ(rc, 0) << err;
  EXPECT_NE(job.find(" TimeLimit=00:20:00 "), std::string::npos) << job;
  EXPECT_NE(job.find(" MinMemoryNode=300M "), std::string::npos) << job;
  EXPECT_NE(job.find(" Comment=tiny; $(touch PWNED) `x` #1 "), std::string::npos) << job;
  EXPECT_TRUE(std::filesystem::exists(farm.file("build/farm/slurm/logs")));

  for (int f = 0; f < 3; ++f) {
    const std::string name = "renders/farm/beauty.000" + std::to_string(f) + ".exr";
    ASSERT_TRUE(std::filesystem::exists(farm.file(name))) << name;
    ExrFrame a = readExr(local.file(name)), b = readExr(farm.file(name));
    ASSERT_EQ(a.rgba.size(), b.rgba.size());
    double worst = 0;
    for (size_t i = 0; i < a.rgba.size(); ++i)
      worst = std::max(worst, double(std::abs(a.rgba[i] - b.rgba[i])));
    EXPECT_EQ(worst, 0.0) << name << ": the farm frame differs from the local one";
    EXPECT_EQ(a.t, b.t);
    EXPECT_EQ(a.partId, b.partId);
  }
  EXPECT_TRUE(std::filesystem::exists(farm.file("renders/farm/farm.mp4")));
  EXPECT_TRUE(std::filesystem::exists(farm.file("renders/farm/contact_sheet.png")));
  if (startedHere) runCommand(slurmLocal + " stop", &out, &err);
}

}  // namespace
}  // namespace charmix
