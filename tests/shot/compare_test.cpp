// The comparison shot (`compare:`): its keys are validated like the rest of the shot, and
// its plan runs every method at every frame's t, renders each with the shot's camera and
// assembles one grid per frame.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "core/errors.h"
#include "shot/ninja_plan.h"
#include "shot/shot_file.h"
#include "testkit/temp_dir.h"

namespace charmix {
namespace {

using testing::TempDir;
using testing::writeText;

class CompareShot : public ::testing::Test {
 protected:
  void SetUp() override {
    writeText(dir.file("a.glb"), "x");
    writeText(dir.file("b.glb"), "x");
  }
  // A compare shot needs a fixed camera: one goes after `extra` (so the line numbers of
  // the section stay), unless `extra` brings its own.
  std::string write(const std::string& extra) {
    std::string p = dir.file("cmp.yaml");
    const bool camera =
        extra.find("\ncamera:") != std::string::npos || extra.rfind("camera:", 0) == 0;
    writeText(p, base + extra + (camera ? "" : kCamera));
    return p;
  }
  const std::string kCamera = "camera: {position: [0, 1, 5], look_at: [0, 1, 0], fov: 30}\n";
  std::string errorOf(const std::string& extra, const std::vector<std::string>& overrides = {}) {
    std::string p = write(extra);
    try {
      loadShot(p, overrides);
    } catch (const InputError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no error for:\n" << extra;
    return "";
  }
  Plan plan(const std::string& compare, const std::vector<std::string>& overrides = {}) {
    return planShot(loadShot(write(compare), overrides),
                    {"cmp.yaml", overrides, "/opt/charmix/bin", ""});
  }
  TempDir dir;
  // Lines 1-6; a compare section follows from line 7.
  const std::string base =
      "version: 1\n"
      "name: cmp\n"
      "source: a.glb\n"
      "target: b.glb\n"
      "frames: {start: 0, end: 4}\n"
      "t: {keys: [[0, 0], [4, 1]]}\n";
  const std::string all =
      "compare:\n"
      "  methods: [charmix, sdf-lerp, levelset-morph, conv-wasserstein]\n"
      "  layout: grid\n"
      "  labels: true\n";
};

std::vector<const PlanStep*> stepsOf(const Plan& p, const std::string& stage) {
  std::vector<const PlanStep*> out;
  for (const PlanStep& s : p.graph.steps)
    if (s.stage == stage) out.push_back(&s);
  return out;
}

bool has(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

TEST_F(CompareShot, ReadsTheSectionAndItsDefaults) {
  Shot s = loadShot(write(all));
  ASSERT_TRUE(s.compare.enabled);
  EXPECT_EQ(s.compare.methods, (std::vector<std::string>{"charmix", "sdf-lerp", "levelset-morph",
                                                         "conv-wasserstein"}));
  EXPECT_FALSE(s.compare.row);
  EXPECT_TRUE(s.compare.labels);
  EXPECT_EQ(s.compare.columns(), 2);
  EXPECT_EQ(s.compare.resolution, 0);
  EXPECT_EQ(s.methodFramePath("sdf-lerp", 3), "renders/cmp/sdf-lerp/beauty.0003.exr");
  s =
      loadShot(write("compare: {methods: [sdf-lerp, conv-wasserstein, levelset-morph], layout: "
                     "row, labels: false, "
                     "resolution: 40, sigma: 0.5, iterations: 30}\n"));
  EXPECT_EQ(s.compare.columns(), 3);
  EXPECT_FALSE(s.compare.labels);
  EXPECT_EQ(s.compare.resolution, 40);
  EXPECT_EQ(s.compare.sigma, 0.5);
  EXPECT_EQ(s.compare.iterations, 30);
  EXPECT_FALSE(loadShot(write("")).compare.enabled);
}

TEST_F(CompareShot, BadKeysNameTheirPathAndLine) {
  std::string e = errorOf("compare:\n  methods: [charmix, sdf-lerp]\n  layuot: grid\n");
  EXPECT_NE(e.find("compare.layuot (line 9): unknown key (allowed: iterations, labels, layout, "
                   "methods, resolution, sigma)"),
            std::string::npos)
      << e;
  e = errorOf("compare:\n  methods: [charmix, neuromorph]\n");
  EXPECT_NE(e.find("compare.methods[1] (line 8): unknown method 'neuromorph' (charmix, sdf-lerp, "
                   "levelset-morph, "
                   "conv-wasserstein)"),
            std::string::npos)
      << e;
  e = errorOf("compare:\n  methods: [sdf-lerp, charmix, sdf-lerp]\n");
  EXPECT_NE(e.find("compare.methods[2] (line 8): 'sdf-lerp' is listed twice"), std::string::npos)
      << e;
  e = errorOf("compare:\n  methods: [charmix]\n");
  EXPECT_NE(e.find("compare.methods (line 8): expected a list of two or more"), std::string::npos)
      << e;
  e = errorOf("compare:\n  methods: sdf-lerp\n");
  EXPECT_NE(e.find("compare.methods (line 8): expected a list of two or more"), std::string::npos)
      << e;
  e = errorOf("compare:\n  layout: grid\n");
  EXPECT_NE(e.find("compare.methods (line 8): missing"), std::string::npos) << e;
  e = errorOf("compare:\n  methods: [charmix, sdf-lerp]\n  layout: mosaic\n");
  EXPECT_NE(e.find("compare.layout (line 9): expected grid or row, got 'mosaic'"),
            std::string::npos)
      << e;
  e = errorOf("compare: {methods: [charmix, sdf-lerp], labels: maybe}\n");
  EXPECT_NE(e.find("compare.labels (line 7): expected true or false, got 'maybe'"),
            std::string::npos)
      << e;
  e = errorOf("compare: {methods: [charmix, sdf-lerp], resolution: 8}\n");
  EXPECT_NE(e.find("compare.resolution (line 7): 8 is outside [16, 512]"), std::string::npos) << e;
  e = errorOf("compare: {methods: [charmix, sdf-lerp], sigma: 0.1}\n");
  EXPECT_NE(e.find("compare.sigma (line 7): 0.1 is outside [0.25, 1000]"), std::string::npos) << e;
  e = errorOf("compare: [charmix, sdf-lerp]\n");
  EXPECT_NE(e.find("compare (line 7): expected a map, got a list"), std::string::npos) << e;
  e = errorOf("", {"compare={methods: [charmix, lerp]}"});
  EXPECT_NE(e.find("compare.methods[1] (from --set): unknown method 'lerp'"), std::string::npos)
      << e;
}

TEST_F(CompareShot, IsARestPoseShot) {
  // The baselines morph the rest shapes: a posed charmix column would not compare alike.
  std::string e = errorOf(all + "animation: {clip: 'source:#0'}\n");
  EXPECT_NE(e.find("animation.clip (line 11): a compare shot is a rest-pose shot"),
            std::string::npos)
      << e;
}

TEST_F(CompareShot, NeedsAFixedCamera) {
  // Auto and turntable cameras frame each method's mesh on its own: the cells would not
  // show the methods at one scale.
  std::string e = errorOf(all + "camera: auto\n");
  EXPECT_NE(e.find("cmp.yaml: camera (line 11): a compare shot needs a fixed camera"),
            std::string::npos)
      << e;
  e = errorOf(all + "camera: {turntable: 24}\n");
  EXPECT_NE(e.find("camera (line 11): a compare shot needs a fixed camera"), std::string::npos)
      << e;
  e = errorOf(all, {"camera=auto"});
  EXPECT_NE(e.find("camera (from --set): a compare shot needs a fixed camera"), std::string::npos)
      << e;
  EXPECT_NO_THROW(loadShot(write(all)));
}

TEST_F(CompareShot, PlansEveryMethodAtEveryFrameAndOneGridPerFrame) {
  Plan p = plan(all + "  resolution: 40\n  sigma: 0.5\n  iterations: 30\n");
  const int frames = 5, methods = 4;
  EXPECT_EQ(stepsOf(p, "render").size(), size_t(frames * methods));
  EXPECT_EQ(stepsOf(p, "baseline").size(), size_t(frames * (methods - 1)));
  EXPECT_EQ(stepsOf(p, "blend").size(), size_t(frames));
  EXPECT_EQ(stepsOf(p, "pose").size(), size_t(frames));
  EXPECT_EQ(stepsOf(p, "grid").size(), size_t(frames));
  EXPECT_EQ(stepsOf(p, "video").size(), 1u);
  EXPECT_EQ(stepsOf(p, "contact-sheet").size(), 1u);
  EXPECT_EQ(p.graph.frameStage, "grid");
  ASSERT_EQ(p.frames.size(), size_t(frames));
  EXPECT_EQ(p.frames[2], "renders/cmp/beauty.0002.png");  // the shot's frames are its grids

  // A baseline at the frame's t reads the segment and voxelize outputs, nothing per frame.
  const PlanStep* lm = nullptr;
  for (const PlanStep* s : stepsOf(p, "baseline"))
    if (s->id == "levelset-morph.0001") lm = s;
  ASSERT_NE(lm, nullptr);
  EXPECT_EQ(lm->outputs, (std::vector<std::string>{"build/cmp/frames/levelset-morph.0001.vdb",
                                                   "build/cmp/frames/levelset-morph.0001.ply"}));
  EXPECT_EQ(lm->inputs,
            (std::vector<std::string>{"build/cmp/source/rig.json", "build/cmp/source/parts.vdb",
                                      "build/cmp/target/rig.json", "build/cmp/target/parts.vdb"}));
  const std::string cmd = shellCommand(lm->argv);
  EXPECT_NE(cmd.find("--method levelset-morph --source build/cmp/source/rig.json --target "
                     "build/cmp/target/rig.json --t 0.25 "),
            std::string::npos)
      << cmd;
  EXPECT_NE(cmd.find("--resolution 40"), std::string::npos) << cmd;
  EXPECT_EQ(cmd.find("--sigma"), std::string::npos) << "sigma is conv-wasserstein's: " << cmd;
  for (const PlanStep* s : stepsOf(p, "baseline"))
    if (s->id == "conv-wasserstein.0001") {
      const std::string c = shellCommand(s->argv);
      EXPECT_NE(c.find("--resolution 40 --sigma 0.5 --iterations 30"), std::string::npos) << c;
    }

  // Every render of a frame has the same camera and size; only the mesh and EXR differ,
  // and charmix's names its mattes by the unified bones its mesh is labelled with.
  std::vector<std::string> tails;
  int named = 0;
  for (const PlanStep* s : stepsOf(p, "render"))
    if (s->frame == 3) {
      std::vector<std::string> a = s->argv;
      a.erase(a.begin() + 1, a.begin() + 4);  // mesh, -o EXR
      auto bones = std::find(a.begin(), a.end(), "--bones");
      if (bones != a.end()) {
        EXPECT_EQ(*(bones + 1), "build/cmp/unified.json");
        a.erase(bones, bones + 2);
        ++named;
      }
      tails.push_back(shellCommand(a));
    }
  EXPECT_EQ(named, 1);
  ASSERT_EQ(tails.size(), size_t(methods));
  for (const std::string& t : tails) EXPECT_EQ(t, tails[0]);

  // The grid reads that frame's four renders, in the shot's order, labelled, 2 x 2.
  const PlanStep* grid = stepsOf(p, "grid")[3];
  EXPECT_EQ(grid->inputs,
            (std::vector<std::string>{"renders/cmp/charmix/beauty.0003.exr",
                                      "renders/cmp/sdf-lerp/beauty.0003.exr",
                                      "renders/cmp/levelset-morph/beauty.0003.exr",
                                      "renders/cmp/conv-wasserstein/beauty.0003.exr"}));
  const std::string g = shellCommand(grid->argv);
  EXPECT_NE(
      g.find("/opt/charmix/scripts/contact-sheet --columns 2 --width 960 -l 'charmix  t=0.75' "
             "renders/cmp/charmix/beauty.0003.exr -l 'sdf-lerp  t=0.75'"),
      std::string::npos)
      << g;
  EXPECT_NE(g.find("-o renders/cmp/beauty.0003.png"), std::string::npos) << g;
  // The video encodes the grids; the sheet has a row per method.
  const PlanStep* video = stepsOf(p, "video")[0];
  EXPECT_EQ(video->inputs, p.frames);
  const PlanStep* sheet = stepsOf(p, "contact-sheet")[0];
  EXPECT_EQ(sheet->inputs.size(), size_t(frames * methods));
  EXPECT_EQ(sheet->inputs[frames], "renders/cmp/sdf-lerp/beauty.0000.exr");
  // The ninja graph has them as edges, the grids under `frames`.
  EXPECT_NE(
      p.ninja.find("build renders/cmp/beauty.0004.png: stage renders/cmp/charmix/beauty.0004.exr"),
      std::string::npos);
  EXPECT_NE(p.ninja.find("build frames: phony renders/cmp/beauty.0000.png"), std::string::npos);
}

TEST_F(CompareShot, WithoutCharmixPlansNoRigStages) {
  Plan p = plan("compare: {methods: [sdf-lerp, levelset-morph], layout: row, labels: false}\n");
  for (const char* stage : {"correspond", "unify", "pose", "blend"})
    EXPECT_TRUE(stepsOf(p, stage).empty()) << stage;
  EXPECT_EQ(stepsOf(p, "segment").size(), 2u);
  EXPECT_EQ(stepsOf(p, "voxelize").size(), 2u);
  EXPECT_EQ(stepsOf(p, "render").size(), 10u);
  const std::string g = shellCommand(stepsOf(p, "grid")[0]->argv);
  EXPECT_NE(g.find("--columns 2 "), std::string::npos) << g;
  EXPECT_NE(g.find("-l ' ' renders/cmp/sdf-lerp/beauty.0000.exr"), std::string::npos)
      << g;  // no label text
}

TEST_F(CompareShot, AChangedTReplansOnlyThatFramesMethods) {
  Plan a = plan(all), b = plan(all, {"t={keys: [[0, 0], [3, 0.75], [4, 0.9]]}"});
  std::vector<std::string> changed;
  for (size_t i = 0; i < a.graph.steps.size(); ++i)
    if (a.graph.steps[i].argv != b.graph.steps[i].argv) changed.push_back(a.graph.steps[i].id);
  // Frame 4's blend, three baselines, four renders and grid; the sheet's label of t=1.
  EXPECT_EQ(changed.size(), 10u);
  EXPECT_TRUE(has(changed, "levelset-morph.0004"));
  EXPECT_TRUE(has(changed, "grid.0004"));
  EXPECT_TRUE(has(changed, "contact_sheet"));
  EXPECT_FALSE(has(changed, "sdf-lerp.0003"));
}

}  // namespace
}  // namespace charmix
