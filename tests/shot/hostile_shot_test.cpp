// Hostile strings in a shot: in a character's file name, in the output pattern, in the clip
// and in the working folder. Each is refused when the shot is planned (naming its key on one
// line) or reaches build.ninja, the Makefile and the Slurm job scripts quoted, so that
// running each of the three with stand-in stages passes it to the stage intact and never
// runs the `touch PWNED` it carries.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/errors.h"
#include "shot/ninja_plan.h"
#include "shot/shot_file.h"
#include "shot/slurm_plan.h"
#include "testkit/temp_dir.h"

namespace fs = std::filesystem;

namespace charmix {
namespace {

using testing::readText;
using testing::runCommand;
using testing::TempDir;
using testing::writeText;

struct Payload {
  const char* name;
  std::string text;
  bool refusedInPath;  ///< in a file name (make cannot quote it) or a newline
  bool refusedInWord;  ///< on a command line (a control character)
};

const std::vector<Payload> kPayloads = {
    {"newline", "a\ntouch PWNED\nb", true, true},
    {"single quote", "a'&&touch PWNED&&'b", false, false},
    {"double quote", "a\"&&touch PWNED&&\"b", false, false},
    {"dollar", "a$(touch PWNED)b", true, false},  // '(' : make's archive members
    {"dollar variable", "a$HOME$$b", false, false},
    {"backtick", "a`touch PWNED`b", false, false},
    {"semicolon", "a;touch PWNED;b", true, false},
    {"and", "a&&touch PWNED&&b", false, false},
    {"hash", "a #b&&touch PWNED", false, false},
    {"spaces", "a b  c&&touch PWNED", false, false},
};

// Stand-in stages and scripts: each logs its arguments, one a line, and succeeds.
void writeStubs(const std::string& bin, const std::string& log) {
  fs::create_directories(bin);
  for (const char* name : {"charmix-segment", "charmix-voxelize", "charmix-correspond",
                           "charmix-unify", "charmix-pose", "charmix-blend", "charmix-render",
                           "charmix-shot", "png-to-mp4", "contact-sheet"}) {
    const std::string f = bin + "/" + name;
    writeText(f, "#!/bin/sh\nprintf '%s\\n' \"$0\" \"$@\" >> '" + log + "'\nexit 0\n");
    fs::permissions(f, fs::perms::owner_all);
  }
}

bool anyPwned(const std::string& dir) {
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().filename() == "PWNED") return true;
  return false;
}

// Every place of a shot a string may sit.
enum class Place { SourceFile, Output, Clip, WorkingFolder };
const char* placeName(Place p) {
  switch (p) {
    case Place::SourceFile: return "source file";
    case Place::Output: return "output";
    case Place::Clip: return "clip";
    default: return "working folder";
  }
}

class HostileShot : public ::testing::Test {
 protected:
  // Lays out a run folder for `payload` at `place`; returns the run folder.
  std::string layOut(const std::string& payload, Place place) {
    const std::string run =
        dir.file(place == Place::WorkingFolder ? "w" + payload : std::string("run"));
    fs::create_directories(run);
    const std::string source = place == Place::SourceFile ? payload + ".glb" : "a.glb";
    writeText(run + "/" + source, "x");
    writeText(run + "/b.glb", "x");
    const std::string clip = place == Place::Clip ? "source:" + payload : "source:#0";
    std::string yaml = "version: 1\nname: p\nsource: " + nlohmann::json(source).dump() +
                       "\ntarget: b.glb\nanimation: {clip: " + nlohmann::json(clip).dump() +
                       "}\nframes: {start: 0, end: 0}\n";
    if (place == Place::Output)
      yaml += "output: " + nlohmann::json("renders/" + payload + "/beauty.####.exr").dump() + "\n";
    writeStubs(dir.file("bin"), dir.file("calls.log"));
    writeText(run + "/shot.yaml", yaml);
    return run;
  }
  PlanSettings settings(const std::string& run) {
    return {run + "/shot.yaml", {}, dir.file("bin"), dir.file("bin")};
  }
  // Writes the plan's files under `run` (planShot() is pure; writePlan() writes under the
  // process's folder).
  void writeFiles(const std::string& run, const Plan& p, const SlurmPlan& sp) {
    fs::create_directories(run + "/" + p.buildDir + "/commands");
    fs::create_directories(run + "/" + sp.logDir);
    for (const auto& [path, cmd] : p.commandStamps) writeText(run + "/" + path, cmd);
    writeText(run + "/" + p.makefilePath, p.makefile);
    writeText(run + "/" + p.ninjaPath, p.ninja);
    for (const SlurmJob& j : sp.jobs) writeText(run + "/" + j.scriptPath, j.script);
  }
  TempDir dir;
};

TEST_F(HostileShot, EveryStringIsRefusedAtPlanningOrReachesTheStagesIntact) {
  int planned = 0, refused = 0;
  for (const Payload& pl : kPayloads)
    for (Place place : {Place::SourceFile, Place::Output, Place::Clip, Place::WorkingFolder}) {
      SCOPED_TRACE(std::string(pl.name) + " in the " + placeName(place));
      fs::remove_all(dir.path());
      fs::create_directories(dir.path());
      const std::string run = layOut(pl.text, place);
      const bool path = place != Place::Clip;
      // '$' is refused in the output pattern, and a second run of '#' there is a second
      // frame number.
      // and the working folder sits in the job scripts' #SBATCH lines, where sbatch reads
      // double quotes but no escape for one.
      const bool slurmRefused = place == Place::WorkingFolder && !pl.refusedInPath &&
                                pl.text.find('"') != std::string::npos;
      const bool expectRefused =
          path ? pl.refusedInPath || slurmRefused ||
                     (place == Place::Output && pl.text.find_first_of("$#") != std::string::npos)
               : pl.refusedInWord;
      Plan p;
      SlurmPlan sp;
      std::string error;
      try {
        Shot shot = loadShot(run + "/shot.yaml");
        p = planShot(shot, settings(run));
        SlurmSettings ss;
        ss.runDir = run;
        sp = planSlurm(p.graph, ss);
      } catch (const std::exception& e) {
        error = e.what();
      }
      if (expectRefused) {
        ++refused;
        ASSERT_FALSE(error.empty()) << "planned";
        EXPECT_EQ(error.find('\n'), std::string::npos) << error;
        const char* key = place == Place::SourceFile ? "source"
                          : place == Place::Output   ? "output"
                          : place == Place::Clip     ? "animation.clip"
                                                     : "source";
        if (slurmRefused)
          EXPECT_NE(error.find("slurm: the run folder"), std::string::npos) << error;
        else
          EXPECT_NE(error.find(std::string(": ") + key + " (line "), std::string::npos) << error;
        EXPECT_FALSE(fs::exists(run + "/build")) << "a refused shot wrote its plan";
        continue;
      }
      ++planned;
      ASSERT_TRUE(error.empty()) << error;
      writeFiles(run, p, sp);
      // The word the payload sits in, as the stage must receive it.
      const std::string word = place == Place::Clip     ? "source:" + pl.text
                               : place == Place::Output ? "renders/" + pl.text + "/beauty.0000.exr"
                                                        : run + "/" + (place == Place::SourceFile
                                                                           ? pl.text + ".glb"
                                                                           : "a.glb");
      std::string q = "'";
      for (char c : run) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
      q += "'";
      const std::vector<std::pair<std::string, std::string>> backEnds = {
          {"ninja", "cd " + q + " && ninja -f build/p/build.ninja"},
          {"make", "cd " + q + " && make -s -f build/p/Makefile"},
      };
      std::vector<std::pair<std::string, std::string>> runs = backEnds;
      std::string slurm = "cd " + q;
      for (const SlurmJob& j : sp.jobs)
        slurm += " && SLURM_ARRAY_TASK_ID=0 bash " + j.scriptPath;
      runs.push_back({"slurm", slurm});
      for (const auto& [name, cmd] : runs) {
        SCOPED_TRACE(name);
        fs::remove(dir.file("calls.log"));
        fs::remove_all(run + "/renders");
        fs::remove(run + "/build/p/.ninja_log");
        std::string out, err;
        int rc = runCommand(cmd, &out, &err);
        EXPECT_EQ(rc, 0) << out << err;
        EXPECT_FALSE(anyPwned(dir.path())) << "the payload ran";
        // Each argument is logged on its own line: the word arrived whole.
        std::string calls = "\n" + readText(dir.file("calls.log"));
        EXPECT_NE(calls.find("\n" + word + "\n"), std::string::npos) << calls;
      }
      // The generated text: every #SBATCH value is in double quotes (sbatch splits these
      // lines at spaces and ends them at '#' outside quotes), the working folder's whole.
      for (const SlurmJob& j : sp.jobs) {
        std::istringstream in(j.script);
        std::string line;
        while (std::getline(in, line))
          if (line.rfind("#SBATCH --", 0) == 0 && line.find('=') != std::string::npos &&
              line.rfind("#SBATCH --array", 0) != 0 && line.rfind("#SBATCH --cpus", 0) != 0 &&
              line.rfind("#SBATCH --kill", 0) != 0 && line.rfind("#SBATCH --ntasks", 0) != 0)
            EXPECT_TRUE(line[line.find('=') + 1] == '"' && line.back() == '"') << line;
      }
      const bool spaces = std::string(pl.name) == "spaces";
      if (place == Place::WorkingFolder)
        EXPECT_NE(sp.jobs[0].script.find("#SBATCH --chdir=\"" + run + "\"\n"), std::string::npos)
            << sp.jobs[0].script;
      // In build.ninja and the Makefile the payload's spaces are escaped on the build lines.
      if (place == Place::SourceFile && spaces) {
        EXPECT_NE(p.ninja.find("a$ b$ $ c&&touch$ PWNED.glb"), std::string::npos) << p.ninja;
        EXPECT_NE(p.makefile.find("a\\ b\\ \\ c&&touch\\ PWNED.glb"), std::string::npos);
      }
    }
  // Both outcomes occur: the table is not all refusals.
  EXPECT_GT(planned, 20);
  EXPECT_GT(refused, 8);
}

TEST_F(HostileShot, ANewlineInASetValueOrTheShotsPathIsRefusedOnOneLine) {
  const std::string run = layOut("plain", Place::Clip);
  const std::string shotPath = run + "/shot.yaml";
  Shot shot = loadShot(shotPath);
  try {
    planShot(shot, {shotPath, {"render.spp=4\n  cmd = touch PWNED"}, dir.file("bin"), dir.file("bin")});
    ADD_FAILURE() << "planned";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--set"), std::string::npos) << e.what();
  }
  const std::string odd = dir.file("s\nx.yaml");
  fs::copy_file(shotPath, odd);
  writeText(dir.file("a.glb"), "x");
  writeText(dir.file("b.glb"), "x");
  try {
    planShot(loadShot(odd), {odd, {}, dir.file("bin"), dir.file("bin")});
    ADD_FAILURE() << "planned";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("newline"), std::string::npos) << e.what();
  }
}

TEST_F(HostileShot, OutputsStayUnderRendersBuildOrTheNamedRoot) {
  const std::string run = layOut("plain", Place::Clip);
  const std::string shot = run + "/shot.yaml";
  for (const char* out : {"../../x/beauty.####.exr", "renders/../../x/beauty.####.exr",
                          "/tmp/x/beauty.####.exr", "elsewhere/beauty.####.exr",
                          "renders/../beauty.####.exr"}) {
    SCOPED_TRACE(out);
    try {
      loadShot(shot, {std::string("output=") + out});
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(": output (from --set): "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("--output-root"), std::string::npos) << e.what();
    }
  }
  for (const char* out : {"renders/a/beauty.####.exr", "build/a/../b/beauty.####.exr",
                          "renders/beauty.####.exr"})
    EXPECT_NO_THROW(loadShot(shot, {std::string("output=") + out})) << out;
  // A root the user names: inside it (absolute or relative), not beside it.
  EXPECT_NO_THROW(loadShot(shot, {"output=" + dir.file("farm/s/beauty.####.exr")}, dir.file("farm")));
  EXPECT_THROW(loadShot(shot, {"output=" + dir.file("farmer/beauty.####.exr")}, dir.file("farm")),
               InputError);
  EXPECT_THROW(loadShot(shot, {"output=" + dir.file("farm/../beauty.####.exr")}, dir.file("farm")),
               InputError);
}

}  // namespace
}  // namespace charmix
