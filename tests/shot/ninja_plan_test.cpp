#include "shot/ninja_plan.h"

#include <gtest/gtest.h>

#include <sstream>

#include "testkit/temp_dir.h"

namespace charmix {
namespace {

using testing::TempDir;
using testing::writeText;

// The lines of the edge that writes `output` (its build line and bindings).
std::string edgeFor(const std::string& ninja, const std::string& output) {
  std::istringstream in(ninja);
  std::string line, edge;
  bool inside = false;
  while (std::getline(in, line)) {
    if (line.rfind("build ", 0) == 0)
      inside = line.find(" " + output) != std::string::npos && line.find(output) < line.find(": ");
    if (inside) edge += line + "\n";
  }
  return edge;
}

class NinjaPlan : public ::testing::Test {
 protected:
  void SetUp() override {
    writeText(dir.file("a.glb"), "x");
    writeText(dir.file("b.gltf"), R"({"buffers": [{"uri": "b.bin"}]})");
    writeText(dir.file("b.bin"), "x");
    writeText(dir.file("shot.yaml"),
              "version: 1\nname: p\nsource: a.glb\ntarget: b.gltf\nanimation: {clip: 'source:#0'}\n"
              "frames: {start: 0, end: 4}\nt: {keys: [[0, 0], [4, 1]]}\n");
  }
  Plan plan(const std::vector<std::string>& overrides = {}) {
    return planShot(loadShot(dir.file("shot.yaml"), overrides),
                    {"shot.yaml", overrides, "/opt/charmix/bin", ""});
  }
  TempDir dir;
};

TEST_F(NinjaPlan, HasOneEdgePerStageOutputAndFrame) {
  Plan p = plan();
  ASSERT_EQ(p.frames.size(), 5u);
  EXPECT_EQ(p.ninjaPath, "build/p/build.ninja");
  for (const char* out :
       {"build/p/source/rig.json", "build/p/target/parts.vdb", "build/p/correspondence.json",
        "build/p/unified.json", "build/p/frames/pose.0003.json", "build/p/frames/blend.0003.vdb",
        "renders/p/beauty.0003.exr"})
    EXPECT_FALSE(edgeFor(p.ninja, out).empty()) << out;
  // The .gltf's buffer is an input of segmenting it, the stages are inputs of their edges.
  std::string seg = edgeFor(p.ninja, "build/p/target/rig.json");
  EXPECT_NE(seg.find(dir.file("b.bin")), std::string::npos) << seg;
  EXPECT_NE(seg.find("/opt/charmix/bin/charmix-segment"), std::string::npos) << seg;
  // A frame's blend depends on its pose and both part fields, not on other frames.
  std::string blend = edgeFor(p.ninja, "build/p/frames/blend.0002.vdb");
  EXPECT_NE(
      blend.find(
          "stage build/p/frames/pose.0002.json build/p/source/parts.vdb build/p/target/parts.vdb"),
      std::string::npos)
      << blend;
  EXPECT_EQ(blend.find("0001"), std::string::npos) << blend;
}

TEST_F(NinjaPlan, PutsEachFramesTOnItsBlendCommand) {
  Plan p = plan();
  EXPECT_NE(edgeFor(p.ninja, "build/p/frames/blend.0000.vdb").find("--t 0 "), std::string::npos);
  EXPECT_NE(edgeFor(p.ninja, "build/p/frames/blend.0001.vdb").find("--t 0.25 "), std::string::npos);
  EXPECT_NE(edgeFor(p.ninja, "build/p/frames/blend.0004.vdb").find("--t 1 "), std::string::npos);
}

TEST_F(NinjaPlan, RepairReachesTheCorrespondCommandOnly) {
  // Repairs are the stage's default: only turning them off shows in the command.
  EXPECT_EQ(edgeFor(plan().ninja, "build/p/correspondence.json").find("repair"), std::string::npos);
  Plan p = plan({"repair=false"});
  EXPECT_NE(edgeFor(p.ninja, "build/p/correspondence.json").find(" --no-repair"),
            std::string::npos);
  EXPECT_EQ(edgeFor(p.ninja, "build/p/unified.json").find("repair"), std::string::npos);
}

TEST_F(NinjaPlan, ACameraChangeLeavesEveryBlendEdgeAlone) {
  Plan a = plan(), b = plan({"camera={turntable: 5}"});
  for (int f = 0; f < 5; ++f) {
    std::string n = "000" + std::to_string(f);
    EXPECT_EQ(edgeFor(a.ninja, "build/p/frames/blend." + n + ".vdb"),
              edgeFor(b.ninja, "build/p/frames/blend." + n + ".vdb"));
    EXPECT_NE(edgeFor(a.ninja, "renders/p/beauty." + n + ".exr"),
              edgeFor(b.ninja, "renders/p/beauty." + n + ".exr"));
  }
}

TEST_F(NinjaPlan, AChangedTKeyChangesOnlyTheFramesWhoseTChanged) {
  // [0,0]-[4,1] linear vs. [0,0]-[2,0.5]-[4,0.8]: frames 0-2 keep t, 3 and 4 change.
  Plan a = plan(), b = plan({"t={keys: [[0, 0], [2, 0.5], [4, 0.8]]}"});
  for (int f = 0; f < 5; ++f) {
    std::string out = "build/p/frames/blend.000" + std::to_string(f) + ".vdb";
    if (f <= 2)
      EXPECT_EQ(edgeFor(a.ninja, out), edgeFor(b.ninja, out)) << f;
    else
      EXPECT_NE(edgeFor(a.ninja, out), edgeFor(b.ninja, out)) << f;
  }
}

TEST_F(NinjaPlan, HoldFramePosesEveryFrameAtOneClipFrameWhileTheRenderFrameMoves) {
  Plan p = plan({"animation.hold_frame=7", "camera={turntable: 5}"});
  for (int f = 0; f < 5; ++f) {
    std::string n = "000" + std::to_string(f);
    EXPECT_NE(edgeFor(p.ninja, "build/p/frames/pose." + n + ".json").find("--frame 7 "),
              std::string::npos)
        << f;
    EXPECT_NE(edgeFor(p.ninja, "renders/p/beauty." + n + ".exr")
                  .find("--frame " + std::to_string(f) + " "),
              std::string::npos)
        << f;
  }
}

TEST_F(NinjaPlan, MakefileEdgesDependOnTheirCommandStamps) {
  Plan p = plan();
  ASSERT_EQ(p.makefilePath, "build/p/Makefile");
  // segment x2, voxelize x2, correspond, unify, pose/blend/render per frame, video, sheet
  EXPECT_EQ(p.commandStamps.size(), 6u + 3u * 5u + 2u);
  for (const auto& [path, cmd] : p.commandStamps) {
    EXPECT_NE(p.makefile.find(path + "\n"), std::string::npos)
        << path;  // a prerequisite of its edge
    EXPECT_NE(p.makefile.find("\t" + cmd), std::string::npos)
        << path;  // and the recipe it stands for
  }
  EXPECT_NE(p.makefile.find("build/p/frames/blend.0001.vdb build/p/frames/blend.0001.ply &:"),
            std::string::npos);
}

TEST_F(NinjaPlan, AssemblesTheVideoFromEveryFrameAndBuildsItByDefault) {
  Plan p = plan({"animation.fps=24"});
  EXPECT_EQ(p.video, "renders/p/p.mp4");
  EXPECT_EQ(p.contactSheet, "renders/p/contact_sheet.png");
  // Each render also writes the frame's composite; the video encodes them all, in order.
  std::string video = edgeFor(p.ninja, p.video);
  std::string frames;
  for (int f = 0; f < 5; ++f) {
    std::string png = "build/p/frames/video.000" + std::to_string(f) + ".png";
    frames += " " + png;
    EXPECT_NE(edgeFor(p.ninja, png).find("--preview " + png), std::string::npos) << png;
  }
  EXPECT_NE(video.find(": stage" + frames + " |"), std::string::npos) << video;
  EXPECT_NE(video.find("/opt/charmix/scripts/png-to-mp4 --fps 24 renders/p/p.mp4" + frames),
            std::string::npos)
      << video;
  // With render.preview the composites are the previews beside the EXRs.
  Plan withPreviews = plan({"render.preview=true"});
  EXPECT_NE(edgeFor(withPreviews.ninja, withPreviews.video).find(" renders/p/beauty.0004.png"),
            std::string::npos);
  // The sheet shows the first and the last frame (all five here), labelled with their t.
  std::string sheet = edgeFor(p.ninja, p.contactSheet);
  EXPECT_NE(sheet.find("-l 'frame 0  t=0.00' renders/p/beauty.0000.exr"), std::string::npos)
      << sheet;
  EXPECT_NE(
      sheet.find("-l 'frame 4  t=1.00' renders/p/beauty.0004.exr -o renders/p/contact_sheet.png"),
      std::string::npos)
      << sheet;
  EXPECT_NE(p.ninja.find("build all: phony frames video contact_sheet\ndefault all\n"),
            std::string::npos);
  // make's default goal is its first rule: all, before any file's rule.
  EXPECT_LT(p.makefile.find("\nall: frames video contact_sheet\n"), p.makefile.find("\nbuild/p/"));
  // An explicit scripts folder (found beside the executables) is used as given.
  Plan q = planShot(loadShot(dir.file("shot.yaml")),
                    {"shot.yaml", {}, "/opt/charmix/bin", "/src/charmix/scripts"});
  EXPECT_NE(edgeFor(q.ninja, q.video).find("/src/charmix/scripts/png-to-mp4 "), std::string::npos);
}

TEST_F(NinjaPlan, EscapesPathsForNinjaAndTheShell) {
  writeText(dir.file("with space.glb"), "x");
  Plan p = plan({"source=with space.glb"});
  std::string seg = edgeFor(p.ninja, "build/p/source/rig.json");
  EXPECT_NE(seg.find("with$ space.glb"), std::string::npos) << seg;  // build line
  EXPECT_NE(seg.find("'" + dir.file("with space.glb") + "'"), std::string::npos) << seg;  // command
}

}  // namespace
}  // namespace charmix
