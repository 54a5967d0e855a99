// Runs the tiny shot through every stage by ninja: the CI check that the planned graph is
// complete (every frame's EXR appears, carrying its t, then the MP4 and contact sheet),
// right at its ends (the first frame's silhouette is the source's, posed by the same pose
// file, the last frame's the target's) and exact (a second ninja does nothing).
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <map>
#include <sstream>
#include <utility>

#include "core/pose.h"
#include "io/character_reader.h"
#include "io/exr_file.h"
#include "io/ply.h"
#include "io/pose_json.h"
#include "shot/t_curve.h"
#include "testkit/temp_dir.h"

namespace charmix {
namespace {

using testing::runCommand;
using testing::TempDir;
using testing::writeText;

const std::string kBin = CHARMIX_BIN_DIR;
const std::string kChars = std::string(CHARMIX_TEST_DATA) + "/characters";
const std::string kSource = kChars + "/cesium_man/CesiumMan.glb";
const std::string kTarget = kChars + "/kaykit_mannequin_medium/Rig_Medium_MovementBasic.glb";

// A fixed camera framing both characters (1.5 and 2.2 tall), so a reference render of
// another mesh sees the scene the same way; a portrait image, since they stand upright.
const char* kPosition = "0,1.15,5.2";
const char* kLookAt = "0,1.1,0";
const int kWidth = 108, kHeight = 192;

std::string tinyShot() {
  return "version: 1\nname: tiny\n"
         "source: " +
         kSource +
         "\n"
         "target: " +
         kTarget +
         "\n"
         "animation: {clip: 'source:#0', root_motion: remove}\n"
         "frames: {start: 0, end: 2}\n"
         "t: {keys: [[0, 0.0, linear], [2, 1.0]]}\n"
         "voxel: {resolution: 96}\n"
         "camera: {position: [" +
         std::string(kPosition) + "], look_at: [" + kLookAt +
         "], fov: 32}\n"
         "render: {width: " +
         std::to_string(kWidth) + ", height: " + std::to_string(kHeight) +
         ", spp: 4, material: parts}\n";
}

// Pixels with alpha > 0.5, row-major.
std::vector<bool> silhouette(const ExrFrame& f) {
  std::vector<bool> s(size_t(f.width) * f.height);
  for (size_t i = 0; i < s.size(); ++i) s[i] = f.rgba[4 * i + 3] > 0.5f;
  return s;
}

double iou(const std::vector<bool>& a, const std::vector<bool>& b) {
  size_t both = 0, either = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    both += a[i] && b[i];
    either += a[i] || b[i];
  }
  return either ? double(both) / double(either) : 0;
}

// The character skinned by one side of a pose file (the pose the blend used), rendered
// alone with the shot's camera and image size.
ExrFrame renderPosed(const TempDir& dir, const std::string& character, const std::string& posePath,
                     bool source, const std::string& name) {
  Character c = loadCharacter(character);
  PoseFile pose = readPoseJson(posePath);
  PlyMesh m;
  m.positions = skinMesh(c, source ? pose.source.world : pose.target.world);
  m.triangles = c.mesh.triangles;
  writePly(dir.file(name + ".ply"), m, "skinned reference");
  std::string out, err;
  int rc = runCommand("'" + kBin + "/charmix-render' '" + dir.file(name + ".ply") + "' -o '" +
                          dir.file(name + ".exr") + "' --width " + std::to_string(kWidth) +
                          " --height " + std::to_string(kHeight) + " --spp 4 --camera-position " +
                          kPosition + " --look-at " + kLookAt + " --fov 32 --quiet",
                      &out, &err);
  EXPECT_EQ(rc, 0) << out << err;
  return readExr(dir.file(name + ".exr"));
}

TEST(ShotEndToEnd, TinyShotRendersEveryFrameAndASecondNinjaDoesNothing) {
  TempDir dir;
  writeText(dir.file("tiny.yaml"), tinyShot());
  std::string out, err;
  int rc = runCommand("cd '" + dir.path() + "' && '" + kBin + "/charmix-shot' run tiny.yaml -j 2",
                      &out, &err);
  ASSERT_EQ(rc, 0) << out << err;
  EXPECT_NE(out.find("3 frames rendered"), std::string::npos) << out;
  EXPECT_NE(out.find("video         renders/tiny/tiny.mp4"), std::string::npos) << out;

  const double expectedT[3] = {0.0, 0.5, 1.0};
  std::vector<ExrFrame> frames;
  for (int f = 0; f < 3; ++f) {
    std::string exr = dir.file("renders/tiny/beauty.000" + std::to_string(f) + ".exr");
    ASSERT_TRUE(std::filesystem::exists(exr)) << exr;
    frames.push_back(readExr(exr));
    const ExrFrame& fr = frames.back();
    EXPECT_EQ(fr.width, kWidth);
    EXPECT_EQ(fr.height, kHeight);
    EXPECT_EQ(fr.frame, f);
    EXPECT_NEAR(fr.t, expectedT[f], 1e-3);  // the header's t follows the curve
    double coverage = 0;
    for (size_t i = 3; i < fr.rgba.size(); i += 4) coverage += fr.rgba[i];
    EXPECT_GT(coverage, 50) << "frame " << f << " shows no character";
  }
  // Per-stage outputs stay under build/<name>/, the timing report beside them.
  EXPECT_TRUE(std::filesystem::exists(dir.file("build/tiny/unified.json")));
  EXPECT_TRUE(std::filesystem::exists(dir.file("build/tiny/frames/blend.0001.ply")));
  std::string timing = testing::readText(dir.file("build/tiny/timing.md"));
  for (const char* stage :
       {"| segment | 2 |", "| voxelize | 2 |", "| render | 3 |", "| video | 1 |"})
    EXPECT_NE(timing.find(stage), std::string::npos) << stage << "\n" << timing;

  // The ends: t = 0 is the source and t = 1 the target, each posed as the shot poses it.
  ExrFrame src =
      renderPosed(dir, kSource, dir.file("build/tiny/frames/pose.0000.json"), true, "source_ref");
  ExrFrame dst =
      renderPosed(dir, kTarget, dir.file("build/tiny/frames/pose.0002.json"), false, "target_ref");
  const double first = iou(silhouette(frames[0]), silhouette(src));
  const double last = iou(silhouette(frames[2]), silhouette(dst));
  const double crossed = iou(silhouette(frames[0]), silhouette(dst));
  std::printf(
      "[ ends     ] alpha IoU: first frame vs source %.3f, last frame vs target %.3f "
      "(first vs target %.3f)\n",
      first, last, crossed);
  EXPECT_GE(first, 0.9);
  EXPECT_GE(last, 0.9);
  EXPECT_LT(crossed, first) << "the check cannot tell the characters apart";

  // Assembled outputs: an MP4 with every frame and the contact sheet.
  rc = runCommand(
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames "
      "-of csv=p=0 '" +
          dir.file("renders/tiny/tiny.mp4") + "'",
      &out, &err);
  ASSERT_EQ(rc, 0) << err;
  EXPECT_EQ(std::stoi(out), 3) << out;
  EXPECT_GT(std::filesystem::file_size(dir.file("renders/tiny/contact_sheet.png")), 1000u);

  rc = runCommand("cd '" + dir.path() + "' && ninja -f build/tiny/build.ninja", &out, &err);
  ASSERT_EQ(rc, 0) << out << err;
  EXPECT_NE(out.find("ninja: no work to do."), std::string::npos) << out;
  // The Makefile plans the same graph: after ninja built it, make finds it up to date too.
  rc = runCommand("cd '" + dir.path() + "' && make -q -f build/tiny/Makefile", &out, &err);
  EXPECT_EQ(rc, 0) << out << err;

  // A camera change re-renders every frame but re-blends none.
  rc = runCommand("(cd '" + dir.path() + "' && '" + kBin +
                      "/charmix-shot' plan tiny.yaml --quiet"
                      " --set 'camera={azimuth: 90}' && ninja -f build/tiny/build.ninja -n)",
                  &out, &err);
  ASSERT_EQ(rc, 0) << out << err;
  EXPECT_NE(out.find("render 0002"), std::string::npos) << out;
  EXPECT_NE(out.find("video "), std::string::npos) << out;  // new frames, new video
  EXPECT_EQ(out.find("blend "), std::string::npos) << out;
  EXPECT_EQ(out.find("pose "), std::string::npos) << out;
  rc = runCommand("cd '" + dir.path() + "' && make -q -f build/tiny/Makefile", &out, &err);
  EXPECT_EQ(rc, 1) << "make should see the changed render commands through their stamps";
}

// Width and height from a PNG's IHDR chunk (big-endian, bytes 16-23).
std::pair<int, int> pngSize(const std::string& path) {
  std::string b = testing::readText(path);
  if (b.size() < 24 || b.compare(12, 4, "IHDR") != 0) return {0, 0};
  auto be = [&](size_t at) {
    return (int(uint8_t(b[at])) << 24) | (int(uint8_t(b[at + 1])) << 16) |
           (int(uint8_t(b[at + 2])) << 8) | int(uint8_t(b[at + 3]));
  };
  return {be(16), be(20)};
}

TEST(ShotEndToEnd, CompareShotAssemblesOneGridPerFrameAndASecondNinjaDoesNothing) {
  TempDir dir;
  writeText(
      dir.file("cmp.yaml"),
      "version: 1\nname: cmp\nsource: " + kSource + "\ntarget: " + kTarget +
          "\nframes: {start: 0, end: 1}\nt: {keys: [[0, 0.0], [1, 1.0]]}\nvoxel: {resolution: 48}\n"
          "compare: {methods: [charmix, sdf-lerp, levelset-morph, conv-wasserstein], layout: grid, "
          "labels: true, resolution: 20, sigma: 0.5, iterations: 10}\n"
          "camera: {position: [" +
          std::string(kPosition) + "], look_at: [" + kLookAt +
          "], fov: 32}\n"
          "render: {width: " +
          std::to_string(kWidth) + ", height: " + std::to_string(kHeight) +
          ", spp: 1, material: clay}\n");
  std::string out, err;
  int rc = runCommand("cd '" + dir.path() + "' && '" + kBin + "/charmix-shot' run cmp.yaml -j 2",
                      &out, &err);
  ASSERT_EQ(rc, 0) << out << err;
  EXPECT_NE(out.find("2 frames rendered"), std::string::npos) << out;
  for (int f = 0; f < 2; ++f) {
    for (const char* m : {"charmix", "sdf-lerp", "levelset-morph", "conv-wasserstein"}) {
      const std::string exr =
          dir.file("renders/cmp/" + std::string(m) + "/beauty.000" + std::to_string(f) + ".exr");
      ASSERT_TRUE(std::filesystem::exists(exr)) << exr;
      ExrFrame fr = readExr(exr);
      EXPECT_EQ(fr.width, kWidth);
      EXPECT_NEAR(fr.t, f, 1e-3);
      double coverage = 0;
      for (size_t i = 3; i < fr.rgba.size(); i += 4) coverage += fr.rgba[i];
      EXPECT_GT(coverage, 50) << exr << " shows no character";
    }
    // 2 x 2 cells at the render's size, 4 pixels apart.
    const std::string grid = dir.file("renders/cmp/beauty.000" + std::to_string(f) + ".png");
    ASSERT_TRUE(std::filesystem::exists(grid)) << grid;
    EXPECT_EQ(pngSize(grid), std::make_pair(2 * kWidth + 4, 2 * kHeight + 4)) << grid;
  }
  rc = runCommand(
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames "
      "-of csv=p=0 '" +
          dir.file("renders/cmp/cmp.mp4") + "'",
      &out, &err);
  ASSERT_EQ(rc, 0) << err;
  EXPECT_EQ(std::stoi(out), 2) << out;
  EXPECT_GT(std::filesystem::file_size(dir.file("renders/cmp/contact_sheet.png")), 1000u);
  std::string timing = testing::readText(dir.file("build/cmp/timing.md"));
  for (const char* stage : {"| baseline | 6 |", "| render | 8 |", "| grid | 2 |"})
    EXPECT_NE(timing.find(stage), std::string::npos) << stage << "\n" << timing;
  rc = runCommand("cd '" + dir.path() + "' && ninja -f build/cmp/build.ninja", &out, &err);
  ASSERT_EQ(rc, 0) << out << err;
  EXPECT_NE(out.find("ninja: no work to do."), std::string::npos) << out;
}

TEST(ShotEndToEnd, BadShotExitsTwoWithOneLineNamingFileKeyAndLine) {
  TempDir dir;
  writeText(dir.file("bad.yaml"), tinyShot() + "render_size: 5\n");
  std::string out, err;
  int rc = runCommand("cd '" + dir.path() + "' && '" + kBin + "/charmix-shot' plan bad.yaml", &out,
                      &err);
  EXPECT_EQ(rc, 2);
  EXPECT_EQ(err.find('\n'), err.size() - 1) << err;
  EXPECT_NE(err.find("charmix-shot: error: bad.yaml: render_size (line 11): unknown key"),
            std::string::npos)
      << err;
  EXPECT_FALSE(
      std::filesystem::exists(dir.file("build/tiny/build.ninja")));  // nothing half-planned

  rc = runCommand("cd '" + dir.path() + "' && '" + kBin + "/charmix-shot' plan bad.yaml -j 2", &out,
                  &err);
  EXPECT_EQ(rc, 2) << err;
  rc = runCommand("cd '" + dir.path() + "' && '" + kBin + "/charmix-shot' run tiny.yaml --dry-run",
                  &out, &err);
  EXPECT_EQ(rc, 2) << err;
  EXPECT_NE(err.find("--dry-run applies to submit, not run"), std::string::npos) << err;
}

std::string replacedIn(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// Nothing of the shot's was made: no plan, no stage output, no frame.
void expectNothingWritten(const TempDir& dir) {
  EXPECT_FALSE(std::filesystem::exists(dir.file("build"))) << "a refused shot wrote build/";
  EXPECT_FALSE(std::filesystem::exists(dir.file("renders"))) << "a refused shot wrote renders/";
}

TEST(ShotEndToEnd, PlanningMistakesExitTwoBeforeAnyStageRuns) {
  const std::string knight = kChars + "/kaykit_knight/Knight.glb";  // no clips
  const std::string still =
      replacedIn(tinyShot(), "animation: {clip: 'source:#0', root_motion: remove}\n",
                 "animation: {root_motion: remove}\n");
  struct Case {
    const char* what;
    std::string yaml, message;
  };
  const std::vector<Case> cases = {
      {"a clip the source lacks", replacedIn(tinyShot(), "source:#0", "source:Run"),
       "bad.yaml: animation.clip (line 5): 'source:Run': the source CesiumMan.glb has no clip "
       "'Run' (has: #0)"},
      {"a target clip on a character without clips",
       replacedIn(replacedIn(tinyShot(), kTarget, knight), "source:#0", "target:Walk"),
       "bad.yaml: animation.clip (line 5): 'target:Walk': the target Knight.glb has no clips"},
      {"a t key past the frames", replacedIn(tinyShot(), "[2, 1.0]]", "[5, 1.0]]"),
       "bad.yaml: t.keys[1][0] (line 7): frame 5 is past frames.end 2"},
      {"a compare shot with a clip", tinyShot() + "compare: {methods: [charmix, sdf-lerp]}\n",
       "bad.yaml: animation.clip (line 5): a compare shot is a rest-pose shot"},
      {"a compare shot with an automatic camera",
       replacedIn(still,
                  "camera: {position: [" + std::string(kPosition) + "], look_at: [" + kLookAt +
                      "], fov: 32}",
                  "camera: auto") +
           "compare: {methods: [charmix, sdf-lerp]}\n",
       "bad.yaml: camera (line 9): a compare shot needs a fixed camera"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    // run: had planning let the mistake through, its stages would have started.
    for (const char* verb : {"run", "plan", "submit --dry-run"}) {
      SCOPED_TRACE(verb);
      TempDir dir;
      writeText(dir.file("bad.yaml"), c.yaml);
      std::string out, err;
      int rc =
          runCommand("cd '" + dir.path() + "' && '" + kBin + "/charmix-shot' " + verb + " bad.yaml",
                     &out, &err);
      EXPECT_EQ(rc, 2) << out << err;
      EXPECT_EQ(err.find('\n'), err.size() - 1) << err;
      EXPECT_EQ(err.find("charmix-shot: error: " + c.message), 0u) << err;
      EXPECT_EQ(out, "");
      expectNothingWritten(dir);
    }
  }
}

TEST(ShotEndToEnd, SlurmOptionsReachTheDryRunsJobScripts) {
  TempDir dir;
  writeText(dir.file("tiny.yaml"), tinyShot());
  std::string out, err;
  int rc = runCommand("cd '" + dir.path() + "' && '" + kBin +
                          "/charmix-shot' submit tiny.yaml --dry-run --cpus-per-task 2 --time 45 "
                          "--mem=6G --account lab --sbatch-arg --qos=low --sbatch-arg=--exclusive",
                      &out, &err);
  ASSERT_EQ(rc, 0) << err;
  int jobs = 0, stages = 0;
  std::istringstream in(out);
  std::string line, job;
  std::map<std::string, int> perJob;
  while (std::getline(in, line)) {
    if (line.rfind("# ==> ", 0) == 0) {
      job = line;
      jobs += line.find("/submit.sh") == std::string::npos;
      continue;
    }
    for (const char* opt :
         {"#SBATCH --cpus-per-task=2", "#SBATCH --time=\"45\"", "#SBATCH --mem=\"6G\"",
          "#SBATCH --account=\"lab\"", "#SBATCH --qos=\"low\"", "#SBATCH --exclusive"})
      if (line == opt) ++perJob[opt];
    if (line.find(kBin + "/charmix-") != std::string::npos) {
      ++stages;
      EXPECT_NE(line.find(" --threads 2"), std::string::npos) << line;
    }
  }
  EXPECT_EQ(jobs,
            9);  // segment and voxelize per character, correspond, unify, frames, video, sheet
  EXPECT_EQ(perJob.size(), 6u) << out;
  for (const auto& [opt, n] : perJob) EXPECT_EQ(n, jobs) << opt;
  EXPECT_EQ(stages, 6 + 3 * 3);
  expectNothingWritten(dir);

  // A hostile value is refused with exit 2, on one line naming the option, before anything
  // is written; a pass-through value sbatch takes whole is quoted.
  for (const std::string& opt :
       {std::string("--time '1:00;touch PWNED'"), std::string("--mem '4G`touch PWNED`'"),
        std::string("--account '$(touch PWNED)'"), std::string("--account 'a\"b'"),
        std::string("--time \"$(printf '1\\n#SBATCH --wrap=x')\""),
        std::string("--sbatch-arg \"$(printf -- '--comment=a\\nb')\""),
        std::string("--sbatch-arg '--comment=a\"b'"),
        std::string("--sbatch-arg '--cpus-per-task=8'")}) {
    SCOPED_TRACE(opt);
    rc = runCommand(
        "cd '" + dir.path() + "' && '" + kBin + "/charmix-shot' submit tiny.yaml --dry-run " + opt,
        &out, &err);
    EXPECT_EQ(rc, 2) << out << err;
    EXPECT_EQ(err.find('\n'), err.size() - 1) << err;
    EXPECT_EQ(out, "");
    EXPECT_FALSE(std::filesystem::exists(dir.file("PWNED")));
    expectNothingWritten(dir);
  }
  rc = runCommand(
      "cd '" + dir.path() + "' && '" + kBin +
          "/charmix-shot' submit tiny.yaml --dry-run --sbatch-arg '--comment=a;b `c` $(d) '\\''e'",
      &out, &err);
  ASSERT_EQ(rc, 0) << err;
  EXPECT_NE(out.find("\n#SBATCH --comment=\"a;b `c` $(d) 'e\"\n"), std::string::npos) << out;
  // The options are submit's.
  rc = runCommand("cd '" + dir.path() + "' && '" + kBin + "/charmix-shot' plan tiny.yaml --mem 4G",
                  &out, &err);
  EXPECT_EQ(rc, 2);
  EXPECT_NE(err.find("--mem applies to submit, not plan"), std::string::npos) << err;
  rc = runCommand(
      "cd '" + dir.path() + "' && '" + kBin + "/charmix-shot' run tiny.yaml --sbatch-arg --qos=x",
      &out, &err);
  EXPECT_EQ(rc, 2);
  EXPECT_NE(err.find("--sbatch-arg applies to submit, not run"), std::string::npos) << err;
  expectNothingWritten(dir);
}

}  // namespace
}  // namespace charmix
