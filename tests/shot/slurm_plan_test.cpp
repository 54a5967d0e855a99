#include "shot/slurm_plan.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "core/errors.h"
#include "shot/ninja_plan.h"
#include "shot/plan_text.h"
#include "testkit/temp_dir.h"

namespace charmix {
namespace {

using testing::readText;
using testing::runCommand;
using testing::TempDir;
using testing::writeText;

class SlurmPlanTest : public ::testing::Test {
 protected:
  void SetUp() override {
    writeText(dir.file("a.glb"), "x");
    writeText(dir.file("b.glb"), "x");
    writeText(dir.file("shot.yaml"),
              "version: 1\nname: p\nsource: a.glb\ntarget: b.glb\nanimation: {clip: 'source:#0'}\n"
              "frames: {start: 3, end: 7}\nt: {keys: [[3, 0], [7, 1]]}\n");
  }
  PlanSettings settings(const std::string& bin = "/opt/charmix/bin") {
    return {"shot.yaml", {}, bin, "/opt/charmix/scripts"};
  }
  ShotPlan steps() { return planSteps(loadShot(dir.file("shot.yaml")), settings()); }
  SlurmSettings slurm(int retries = 2) {
    SlurmSettings s;
    s.runDir = dir.path();
    s.retries = retries;
    return s;
  }
  const SlurmJob& job(const SlurmPlan& p, const std::string& name) {
    for (const SlurmJob& j : p.jobs)
      if (j.name == name) return j;
    ADD_FAILURE() << "no job " << name;
    return p.jobs.at(0);
  }
  std::vector<std::string> after(const SlurmPlan& p, const std::string& name) {
    std::vector<std::string> names;
    for (size_t i : job(p, name).after) names.push_back(p.jobs[i].name);
    return names;
  }
  TempDir dir;
};

TEST_F(SlurmPlanTest, OneJobPerCharacterAndPairStepAndOneArrayForTheFrames) {
  SlurmPlan p = planSlurm(steps(), slurm());
  std::vector<std::string> names;
  for (const SlurmJob& j : p.jobs) names.push_back(j.name);
  EXPECT_EQ(names, (std::vector<std::string>{"segment_source", "voxelize_source", "segment_target",
                                             "voxelize_target", "correspond", "unify", "frames",
                                             "video", "contact_sheet"}));
  const SlurmJob& frames = job(p, "frames");
  EXPECT_EQ(frames.arrayTasks, 5);
  EXPECT_NE(frames.script.find("#SBATCH --array=0-4\n"), std::string::npos);
  EXPECT_NE(frames.script.find("frame=$((3 + SLURM_ARRAY_TASK_ID))"), std::string::npos);
  EXPECT_NE(frames.script.find("#SBATCH --chdir=\"" + dir.path() + "\"\n"), std::string::npos);
  EXPECT_NE(
      frames.script.find("#SBATCH --output=\"" + dir.path() + "/build/p/slurm/logs/frames.%A_%a.out\""),
      std::string::npos);
  for (const SlurmJob& j : p.jobs) EXPECT_EQ(j.arrayTasks > 0, j.name == "frames") << j.name;
}

TEST_F(SlurmPlanTest, EachJobWaitsForTheJobsThatWriteItsInputs) {
  SlurmPlan p = planSlurm(steps(), slurm());
  EXPECT_TRUE(after(p, "segment_source").empty());
  EXPECT_EQ(after(p, "voxelize_source"), std::vector<std::string>{"segment_source"});
  EXPECT_EQ(after(p, "correspond"), (std::vector<std::string>{"segment_source", "segment_target"}));
  EXPECT_EQ(after(p, "frames"),
            (std::vector<std::string>{"segment_source", "voxelize_source", "segment_target",
                                      "voxelize_target", "unify"}));
  EXPECT_EQ(after(p, "video"), std::vector<std::string>{"frames"});
  EXPECT_EQ(after(p, "contact_sheet"), std::vector<std::string>{"frames"});
  // submit.sh passes the ids along in that order.
  EXPECT_NE(
      p.submitScript.find("submit video --dependency=afterok:$job_frames build/p/slurm/video.sh\n"),
      std::string::npos)
      << p.submitScript;
  EXPECT_NE(p.submitScript.find("submit voxelize_target --dependency=afterok:$job_segment_target "),
            std::string::npos)
      << p.submitScript;
}

TEST_F(SlurmPlanTest, RunsExactlyTheCommandsTheNinjaGraphRuns) {
  ShotPlan g = steps();
  SlurmPlan p = planSlurm(g, slurm());
  Plan n = planShot(loadShot(dir.file("shot.yaml")), settings());
  std::string all;
  for (const SlurmJob& j : p.jobs) all += j.script;
  ASSERT_EQ(g.steps.size(), 6u + 3u * 5u + 2u);
  for (const PlanStep& s : g.steps) {
    const std::string cmd = shellCommand(s.argv);
    EXPECT_NE(all.find(cmd), std::string::npos) << s.id;
    EXPECT_NE(n.ninja.find("  cmd = " + cmd + "\n"), std::string::npos)
        << s.id;  // no '$' to double here
  }
  // A frame's three commands sit in its own case branch, in order.
  const std::string& f = job(p, "frames").script;
  size_t branch = f.find("  5)\n"), next = f.find("  6)\n");
  ASSERT_NE(branch, std::string::npos);
  size_t pose = f.find("pose.0005.json --quiet", branch), blend = f.find("--t 0.5 ", branch),
         render = f.find("renders/p/beauty.0005.exr", branch);
  EXPECT_LT(pose, blend);
  EXPECT_LT(blend, render);
  EXPECT_LT(render, next);
}

TEST_F(SlurmPlanTest, RejectsARelativeRunFolder) {
  SlurmSettings s = slurm();
  s.runDir = "relative/dir";
  EXPECT_THROW(planSlurm(steps(), s), ConfigError);
}

// Stand-in stages: pose and blend fail their first call for frame 4, render never fails.
// The array task's retry loop runs the frame again until it succeeds; with no retries the
// task fails at the first failing command.
TEST_F(SlurmPlanTest, AFailedFrameIsRetriedByItsArrayTask) {
  std::filesystem::create_directories(dir.file("bin"));
  for (const char* stage : {"pose", "blend", "render"}) {
    std::string fake = dir.file(std::string("bin/charmix-") + stage);
    std::string marker = dir.file(std::string("failed.") + stage);
    writeText(fake, "#!/bin/sh\necho \"$0 $*\" >> '" + dir.file("calls.log") + "'\n" +
                        (std::string(stage) == "render"
                             ? std::string()
                             : "case \"$*\" in *0004*) if [ ! -e '" + marker + "' ]; then touch '" +
                                   marker + "'; exit 1; fi ;; esac\n") +
                        "exit 0\n");
    std::filesystem::permissions(fake, std::filesystem::perms::owner_all);
  }
  ShotPlan g = planSteps(loadShot(dir.file("shot.yaml")), settings(dir.file("bin")));
  for (int retries : {2, 0}) {
    std::filesystem::remove(dir.file("failed.pose"));
    std::filesystem::remove(dir.file("failed.blend"));
    std::filesystem::remove(dir.file("failed.render"));
    std::filesystem::remove(dir.file("calls.log"));
    SlurmPlan p = planSlurm(g, slurm(retries));
    std::string script = dir.file("frames.sh");
    writeText(script, job(p, "frames").script);
    std::string out, err;
    // Task 1 is frame 4 (the array starts at frame 3).
    int rc = runCommand("cd '" + dir.path() + "' && SLURM_ARRAY_TASK_ID=1 bash '" + script + "'",
                        &out, &err);
    std::string calls = readText(dir.file("calls.log"));
    if (retries == 2) {
      EXPECT_EQ(rc, 0) << err;
      // pose fails, then pose and blend (fails), then all three: 6 calls over 3 attempts.
      EXPECT_EQ(std::count(calls.begin(), calls.end(), '\n'), 6) << calls;
      EXPECT_NE(err.find("frame 4 failed (attempt 2 of 3); retrying"), std::string::npos) << err;
    } else {
      EXPECT_EQ(rc, 1);
      EXPECT_NE(err.find("frame 4 failed after 1 attempts"), std::string::npos) << err;
      EXPECT_EQ(calls.find("charmix-blend"), std::string::npos) << "blend ran after pose failed";
    }
    EXPECT_TRUE(
        std::filesystem::is_directory(dir.file("build/p/frames")));  // made before the commands
  }
}

TEST_F(SlurmPlanTest, TimeMemAccountAndExtraOptionsReachEveryJobAndThreadsMatchTheCpus) {
  SlurmSettings ss = slurm();
  ss.cpusPerTask = 3;
  ss.time = "1:30:00";
  ss.mem = "4G";
  ss.account = "lab_7";
  ss.extraArgs = {"--qos=high", "--exclusive", "--comment=shot p"};
  SlurmPlan p = planSlurm(steps(), ss);
  ASSERT_EQ(p.jobs.size(), 9u);
  for (const SlurmJob& j : p.jobs) {
    SCOPED_TRACE(j.name);
    for (const char* line :
         {"#SBATCH --cpus-per-task=3\n", "#SBATCH --time=\"1:30:00\"\n", "#SBATCH --mem=\"4G\"\n",
          "#SBATCH --account=\"lab_7\"\n", "#SBATCH --qos=\"high\"\n", "#SBATCH --exclusive\n",
          "#SBATCH --comment=\"shot p\"\n"})
      EXPECT_NE(j.script.find(line), std::string::npos) << line << j.script;
    // sbatch reads #SBATCH lines only above the first command.
    EXPECT_LT(j.script.rfind("#SBATCH "), j.script.find("\nattempt() {")) << j.script;
  }
  // Every charmix stage of every job runs on the CPUs its job asked for; the scripts that
  // assemble the video and the sheet are not charmix stages and take no --threads.
  int stages = 0;
  for (const SlurmJob& j : p.jobs) {
    std::istringstream in(j.script);
    std::string line;
    while (std::getline(in, line)) {
      if (line.find("/opt/charmix/bin/charmix-") == std::string::npos) continue;
      ++stages;
      EXPECT_NE(line.find(" --threads 3"), std::string::npos) << line;
      EXPECT_EQ(line.find("--threads"), line.rfind("--threads")) << line;
    }
  }
  EXPECT_EQ(stages, 6 + 3 * 5);
  // Without the options the scripts carry none of them.
  SlurmPlan plain = planSlurm(steps(), slurm());
  for (const char* opt : {"--time", "--mem", "--account", "--qos"})
    EXPECT_EQ(plain.jobs[0].script.find(opt), std::string::npos) << opt;
  EXPECT_NE(plain.jobs[0].script.find(" --threads 1"), std::string::npos) << plain.jobs[0].script;
}

TEST_F(SlurmPlanTest, HostileOptionValuesAreRefusedOrReachSbatchQuoted) {
  const std::vector<std::string> hostile = {"1:00\n#SBATCH --wrap=touch PWNED",
                                            "a\"b",
                                            "$(touch PWNED)",
                                            "`touch PWNED`",
                                            "1;touch PWNED",
                                            "a'b",
                                            "1 2"};
  for (const std::string& v : hostile) {
    SCOPED_TRACE(visibleText(v));
    for (const char* which : {"time", "mem", "account"}) {
      SlurmSettings ss = slurm();
      (std::string(which) == "time"  ? ss.time
       : std::string(which) == "mem" ? ss.mem
                                     : ss.account) = v;
      const std::string why = slurmSettingsProblem(ss);
      EXPECT_EQ(why.rfind(std::string("--") + which + ": ", 0), 0u) << why;
      EXPECT_EQ(why.find('\n'), std::string::npos) << why;
      EXPECT_THROW(planSlurm(steps(), ss), ConfigError);
    }
  }
  // Refused extra options: what an #SBATCH line cannot carry, short spellings, and the
  // options the plan sets itself.
  for (const std::string& a :
       {std::string("--comment=a\nb"), std::string("--comment=a\"b"), std::string("-q high"),
        std::string("qos=high"), std::string("--array=0-3"), std::string("--cpus-per-task=8"),
        std::string("--dependency=afterok:1"), std::string("--wrap=touch PWNED"),
        std::string("--output=/tmp/x"), std::string("--qos high")}) {
    SCOPED_TRACE(visibleText(a));
    SlurmSettings ss = slurm();
    ss.extraArgs = {a};
    const std::string why = slurmSettingsProblem(ss);
    EXPECT_EQ(why.rfind("--sbatch-arg '", 0), 0u) << why;
    EXPECT_EQ(why.find('\n'), std::string::npos) << why;
    EXPECT_THROW(planSlurm(steps(), ss), ConfigError);
  }
  SlurmSettings ss = slurm();
  ss.extraArgs = {"--cpus-per-task=8"};
  EXPECT_NE(slurmSettingsProblem(ss).find("use charmix-shot --cpus-per-task"), std::string::npos);

  // Accepted: the value in double quotes, where sbatch takes it whole and bash sees a
  // comment. Running the job with stand-in stages runs nothing the value carries.
  std::filesystem::create_directories(dir.file("bin"));
  for (const char* stage : {"pose", "blend", "render"}) {
    std::string fake = dir.file(std::string("bin/charmix-") + stage);
    writeText(fake, "#!/bin/sh\nexit 0\n");
    std::filesystem::permissions(fake, std::filesystem::perms::owner_all);
  }
  ss.extraArgs = {"--comment=a;touch PWNED; $(touch PWNED) `touch PWNED` 'q' $HOME #x"};
  SlurmPlan p =
      planSlurm(planSteps(loadShot(dir.file("shot.yaml")), settings(dir.file("bin"))), ss);
  const std::string& frames = job(p, "frames").script;
  EXPECT_NE(
      frames.find("\n#SBATCH --comment=\"a;touch PWNED; $(touch PWNED) `touch PWNED` 'q' $HOME "
                  "#x\"\n"),
      std::string::npos)
      << frames;
  writeText(dir.file("frames.sh"), frames);
  std::string out, err;
  int rc =
      runCommand("cd '" + dir.path() + "' && SLURM_ARRAY_TASK_ID=0 bash frames.sh", &out, &err);
  EXPECT_EQ(rc, 0) << err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("PWNED")));
}

}  // namespace
}  // namespace charmix
