// Atomic outputs under SIGKILL: a stage killed at random moments leaves the old file or
// none, never a truncated one; its temporaries are removed by the next run; and a shot's
// ninja graph killed mid-run finishes with the files of an uninterrupted run.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <thread>

#include "reliability/reliability_kit.h"
#include "testkit/temp_dir.h"

extern char** environ;

namespace charmix {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

/// Starts `argv` in its own process group (so a kill reaches its children too).
pid_t spawn(const std::vector<std::string>& argv, const std::string& cwd = "") {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  std::vector<std::string> sh;
  pid_t pid = -1;
  int rc;
  if (cwd.empty()) {
    rc = posix_spawn(&pid, args[0], &fa, &attr, args.data(), environ);
  } else {  // posix_spawn has no chdir: go through sh -c 'cd DIR && exec ...'
    std::string line = "cd '" + cwd + "' && exec";
    for (const std::string& a : argv) line += " '" + a + "'";
    sh = {"/bin/sh", "-c", line};
    std::vector<char*> shArgs;
    for (std::string& a : sh) shArgs.push_back(a.data());
    shArgs.push_back(nullptr);
    rc = posix_spawn(&pid, "/bin/sh", &fa, &attr, shArgs.data(), environ);
  }
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  return rc == 0 ? pid : -1;
}

/// Waits for `pid`; returns its exit code, or 128+signal.
int reap(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// One stage writing `output` with `argv`; `oldArgv` writes a different valid file there.
struct KillCase {
  std::string name;
  std::vector<std::string> argv, oldArgv;
  std::string output;
};

/// At least 20 SIGKILLs at random moments of `k`'s run: afterwards `output` is absent,
/// the old file, or the complete new one, byte for byte.
void killLoop(const KillCase& k, int kills, unsigned seed) {
  // The complete new file and the old one, from uninterrupted runs.
  auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(reap(spawn(k.argv)), 0) << k.name;
  const double full = secondsSince(t0);
  const std::string fresh = testing::withoutCapDate(testing::readText(k.output));
  ASSERT_FALSE(fresh.empty());
  ASSERT_EQ(reap(spawn(k.oldArgv)), 0) << k.name << " (old)";
  const std::string oldBytes = testing::readText(k.output), old = testing::withoutCapDate(oldBytes);
  ASSERT_NE(old, fresh) << k.name << ": the old and new files must differ to tell them apart";

  std::mt19937 rng(seed);
  int killed = 0, absent = 0, keptOld = 0, complete = 0;
  for (int i = 0; i < kills; ++i) {
    const bool startWithOld = i % 2 == 0;
    std::error_code ec;
    if (startWithOld) {
      std::ofstream(k.output, std::ios::binary) << oldBytes;
    } else {
      fs::remove(k.output, ec);
    }
    // Uniform over the run, most kills mid-write and a few after it finished.
    const double delay = std::uniform_real_distribution<double>(0.0, 1.1 * full)(rng);
    pid_t pid = spawn(k.argv);
    ASSERT_GT(pid, 0);
    std::this_thread::sleep_for(std::chrono::duration<double>(delay));
    if (::kill(-pid, SIGKILL) == 0) ++killed;
    reap(pid);
    if (!fs::exists(k.output)) {
      EXPECT_FALSE(startWithOld) << k.name << " kill " << i << ": the old file vanished";
      ++absent;
      continue;
    }
    const std::string now = testing::withoutCapDate(testing::readText(k.output));
    if (now == old) {
      EXPECT_TRUE(startWithOld) << k.name << " kill " << i;
      ++keptOld;
    } else {
      EXPECT_TRUE(now == fresh) << k.name << " kill " << i << " after " << delay
                                << " s: a partial or different file (" << now.size() << " of "
                                << fresh.size() << " bytes)";
      ++complete;
    }
  }
  EXPECT_GE(killed, kills * 3 / 4) << "most runs should still have been running";
  // The next complete run writes the new file and removes the killed runs' temporaries.
  ASSERT_EQ(reap(spawn(k.argv)), 0);
  EXPECT_TRUE(testing::withoutCapDate(testing::readText(k.output)) == fresh);
  const auto left = testing::tempLeftovers(fs::path(k.output).parent_path().string());
  EXPECT_TRUE(left.empty()) << left.size() << " temporaries left, e.g. " << left.front();
  std::printf("[ kill loop ] %s: %d runs (%.2f s each), %d killed: %d absent, %d old, %d new\n",
              k.name.c_str(), kills, full, killed, absent, keptOld, complete);
}

// Temporaries on a shared folder: only one this machine's dead writer left is removed; a
// live writer's, and any written on another machine (whose pid says nothing here), stay.
TEST(AtomicOutputs, AWriterRemovesOnlyTemporariesOfThisMachinesDeadWriters) {
  const std::string& base = testing::baseChain();
  TempDir d;
  const std::string dir = d.file("c");
  testing::copyTree(base, dir);
  char name[256] = {};
  ::gethostname(name, sizeof name - 1);
  std::string host = name;
  for (char& c : host)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-') c = '_';
  // A pid that ran and ended: a reaped child's.
  const pid_t dead = spawn({"/bin/true"});
  reap(dead);
  const std::string live = dir + "/src/.parts.tmp." + host + "." + std::to_string(::getpid()) +
                           ".0123456789abcdef.vdb";
  const std::string other = dir + "/src/.parts.tmp.another-host." + std::to_string(dead) +
                            ".0123456789abcdef.vdb";
  const std::string stale = dir + "/src/.parts.tmp." + host + "." + std::to_string(dead) +
                            ".fedcba9876543210.vdb";
  for (const std::string& f : {live, other, stale}) std::ofstream(f) << "partial";
  ASSERT_EQ(reap(spawn({testing::exe("voxelize"), dir + "/src/rig.json", "-o",
                        dir + "/src/parts.vdb", "--resolution", "32", "--quiet"})),
            0);
  EXPECT_TRUE(fs::exists(live)) << "a live writer's temporary was removed";
  EXPECT_TRUE(fs::exists(other)) << "another machine's temporary was removed";
  EXPECT_FALSE(fs::exists(stale)) << "this machine's dead writer's temporary was kept";
}

TEST(AtomicOutputs, VoxelizeKilledLeavesOldFileOrNone) {
  const std::string& base = testing::baseChain();
  TempDir d;
  const std::string out = d.file("parts.vdb");
  const std::string rig = base + "/dst/rig.json";
  killLoop({"voxelize",
            {testing::exe("voxelize"), rig, "-o", out, "--resolution", "256", "--quiet"},
            {testing::exe("voxelize"), rig, "-o", out, "--resolution", "32", "--quiet"},
            out},
           20, 1);
}

TEST(AtomicOutputs, BlendKilledLeavesOldFileOrNone) {
  const std::string& base = testing::baseChain();
  TempDir d;
  const std::string out = d.file("frame.vdb");
  const std::string pose = base + "/pose.json";
  killLoop({"blend",
            {testing::exe("blend"), "--pose", pose, "-o", out, "--voxel-size", "0.006", "--quiet"},
            {testing::exe("blend"), "--pose", pose, "-o", out, "--quiet"},
            out},
           20, 2);
}

TEST(AtomicOutputs, RenderKilledLeavesOldFileOrNone) {
  const std::string& base = testing::baseChain();
  TempDir d;
  const std::string out = d.file("frame.exr");
  const std::string in = base + "/frame.ply";
  killLoop({"render",
            {testing::exe("render"), in, "-o", out, "--width", "640", "--height", "360", "--spp", "4", "--quiet"},
            {testing::exe("render"), in, "-o", out, "--width", "64", "--height", "36", "--spp", "1", "--quiet"},
            out},
           20, 3);
}

/// Every .vdb, .exr, .ply and .json under `dir`, by path relative to it.
std::map<std::string, std::string> stageFiles(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string ext = e.path().extension().string();
    if (e.is_regular_file() && (ext == ".vdb" || ext == ".exr" || ext == ".ply" || ext == ".json"))
      files[fs::relative(e.path(), dir).string()] = testing::withoutCapDate(testing::readText(e.path().string()));
  }
  return files;
}

// The tiny shot (configs/01), planned and run by ninja, killed (ninja and its jobs) a few
// times mid-run, then finished: the same files as an uninterrupted run of the same plan.
TEST(AtomicOutputs, NinjaKilledMidShotFinishesWithIdenticalFiles) {
  TempDir d;
  std::string shot = testing::readText(std::string(CHARMIX_TEST_DATA) + "/../../configs/01_tiny_walk_t_ramp.yaml");
  const std::string repoTests = fs::canonical(std::string(CHARMIX_TEST_DATA) + "/..").string();
  for (size_t at; (at = shot.find("../tests")) != std::string::npos;) shot.replace(at, 8, repoTests);
  testing::writeText(d.file("tiny.yaml"), shot);
  testing::Run plan = testing::runBounded(testing::exe("shot") + " plan tiny.yaml --quiet", 120, d.path());
  ASSERT_EQ(plan.code, 0) << plan.err;
  const std::vector<std::string> ninja = {"ninja", "-f", "build/tiny_walk/build.ninja", "-j", "2"};

  std::mt19937 rng(4);
  int kills = 0;
  for (int i = 0; i < 4; ++i) {
    pid_t pid = spawn(ninja, d.path());
    std::this_thread::sleep_for(std::chrono::duration<double>(std::uniform_real_distribution<double>(1.0, 6.0)(rng)));
    if (::kill(-pid, SIGKILL) == 0) ++kills;
    reap(pid);
  }
  ASSERT_EQ(reap(spawn(ninja, d.path())), 0) << "ninja after the kills";
  const auto interrupted = stageFiles(d.path());
  EXPECT_TRUE(testing::tempLeftovers(d.path()).empty());

  // The same plan from scratch, uninterrupted, in the same folder (paths inside the
  // stage files are the same then).
  fs::remove_all(d.file("renders"));
  fs::remove_all(d.file("build"));
  fs::remove(d.file(".ninja_log"));
  fs::remove(d.file(".ninja_deps"));
  plan = testing::runBounded(testing::exe("shot") + " plan tiny.yaml --quiet", 120, d.path());
  ASSERT_EQ(plan.code, 0) << plan.err;
  ASSERT_EQ(reap(spawn(ninja, d.path())), 0) << "uninterrupted ninja";
  const auto clean = stageFiles(d.path());
  ASSERT_FALSE(clean.empty());
  EXPECT_EQ(interrupted.size(), clean.size());
  size_t exr = 0;
  for (const auto& [path, bytes] : clean) {
    // Each frame is NAME.exr and its plain copy NAME.rgba.exr (io/exr_file.h).
    exr += path.size() > 9 && path.compare(path.size() - 4, 4, ".exr") == 0 &&
           path.compare(path.size() - 9, 9, ".rgba.exr") != 0;
    auto it = interrupted.find(path);
    ASSERT_NE(it, interrupted.end()) << path << " missing after the interrupted run";
    EXPECT_TRUE(it->second == bytes) << path << " differs from the uninterrupted run";
  }
  EXPECT_EQ(exr, 3u) << "three frames";
  std::printf("[ ninja kills ] %d kills, %zu stage files identical\n", kills, clean.size());
}

}  // namespace
}  // namespace charmix
