#include "reliability/reliability_kit.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <random>
#include <regex>
#include <sstream>

#include "testkit/temp_dir.h"

namespace charmix::testing {

namespace fs = std::filesystem;

std::string binDir() { return CHARMIX_BIN_DIR; }
std::string exe(const std::string& stage) { return binDir() + "/charmix-" + stage; }

Run runBounded(const std::string& commandLine, int timeoutSeconds, const std::string& cwd) {
  Run r;
  // GNU time (installed by scripts/setup) writes "SECONDS KILOBYTES" to its own file: the
  // peak resident set of the command, which timeout(1) waits for.
  TempDir d;
  const std::string measured = d.file("time");
  const bool gnuTime = fs::exists("/usr/bin/time");
  // The shell reports a signalled child as 128+N; timeout(1) as 124 (137 after -k).
  r.code = runCommand((cwd.empty() ? "" : "cd '" + cwd + "' && ") +
                          (gnuTime ? "/usr/bin/time -f '%e %M' -o '" + measured + "' " : "") +
                          "timeout -k 5 " + std::to_string(timeoutSeconds) + " " + commandLine,
                      &r.out, &r.err);
  if (gnuTime) {
    // The figures are the last line ("Command exited with non-zero status N" may precede).
    std::istringstream lines(readText(measured));
    std::string line, last;
    while (std::getline(lines, line))
      if (!line.empty()) last = line;
    std::istringstream in(last);
    double kb = -1;
    if (in >> r.seconds >> kb) r.peakMegabytes = kb / 1024;
  }
  return r;
}

std::vector<std::string> tempLeftovers(const std::string& dir) {
  static const std::regex temp(R"(\..*\.tmp\.[A-Za-z0-9_-]+\.[0-9]+\.[0-9a-f]{16}(\.[A-Za-z0-9]+)?)");
  std::vector<std::string> found;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::end(it);
       it.increment(ec))
    if (std::regex_match(it->path().filename().string(), temp)) found.push_back(it->path().string());
  return found;
}

bool makeChain(const std::string& dir, const ProcCharacter& source, const ProcCharacter& target,
               std::string* why, int resolution) {
  fs::create_directories(dir);
  writeProceduralGltf(source, dir + "/src.gltf");
  writeProceduralGltf(target, dir + "/dst.gltf");
  const std::string res = " --resolution " + std::to_string(resolution);
  // Relative paths, run in `dir`: the stage files then point at each other relatively, so
  // a copy of the folder is self-contained.
  const std::vector<std::string> steps = {
      exe("segment") + " src.gltf -o src --no-preview --quiet",
      exe("segment") + " dst.gltf -o dst --no-preview --quiet",
      exe("voxelize") + " src/rig.json -o src/parts.vdb --quiet" + res,
      exe("voxelize") + " dst/rig.json -o dst/parts.vdb --quiet" + res,
      exe("correspond") + " src/rig.json dst/rig.json -o corr.json --quiet",
      exe("unify") + " corr.json --t 0.5 -o unified.json --quiet",
      exe("pose") + " unified.json -o pose.json --quiet",
      exe("blend") + " --pose pose.json -o frame.vdb --mesh frame.ply --quiet",
      exe("render") + " frame.vdb -o frame.exr --width 32 --height 18 --spp 1 --quiet",
  };
  for (const std::string& s : steps) {
    Run r = runBounded(s, 300, dir);
    if (r.code != 0) {
      if (why) *why = s + "\n -> exit " + std::to_string(r.code) + ": " + r.err;
      return false;
    }
  }
  return true;
}

const std::string& baseChain() {
  static std::unique_ptr<TempDir> dir;
  static std::string path;
  if (!dir) {
    dir = std::make_unique<TempDir>();
    path = dir->file("base");
    std::string why;
    if (!makeChain(path, threeJointChain(), branchingBiped(), &why)) {
      ADD_FAILURE() << "base chain failed: " << why;
      std::abort();
    }
  }
  return path;
}

/// `bytes` with the value of an EXR header's capDate attribute (name, "string", int32
/// size, value) blanked; other files unchanged.
std::string withoutCapDate(std::string bytes) {
  const std::string tag("capDate\0string\0", 15);
  const size_t at = bytes.find(tag);
  if (at == std::string::npos || at + tag.size() + 4 > bytes.size()) return bytes;
  const unsigned char* n = reinterpret_cast<const unsigned char*>(&bytes[at + tag.size()]);
  const size_t len = n[0] | n[1] << 8 | n[2] << 16 | size_t(n[3]) << 24;
  for (size_t i = 0; i < len && at + tag.size() + 4 + i < bytes.size(); ++i) bytes[at + tag.size() + 4 + i] = '0';
  return bytes;
}

void copyTree(const std::string& from, const std::string& to) {
  fs::copy(from, to, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
}

void truncateFile(const std::string& path, double keepFraction) {
  std::string s = readText(path);
  ASSERT_FALSE(s.empty()) << path;
  writeText(path, s.substr(0, static_cast<size_t>(s.size() * keepFraction)));
}

void replaceFirst(const std::string& path, const std::string& from, const std::string& to) {
  std::string s = readText(path);
  size_t at = s.find(from);
  ASSERT_NE(at, std::string::npos) << "'" << from << "' not in " << path;
  s.replace(at, from.size(), to);
  writeText(path, s);
}

void randomBytes(const std::string& path, size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::string s(n, '\0');
  for (char& c : s) c = static_cast<char>(rng());
  writeText(path, s);
}

ProcCharacter jointChain(int n, double height) {
  ProcCharacter c;
  const double step = height / n;
  for (int i = 0; i < n; ++i) {
    c.joints.push_back({"bone_" + std::to_string(i), i - 1,
                        Trs{{0, i == 0 ? 0.0 : step, 0}, {}, {1, 1, 1}}});
    // Alternate sideways offsets so neighbouring parts are not one straight tube.
    const double x = (i % 2 ? 0.2 : -0.2) * step;
    c.parts.push_back({{x, i * step, 0}, {x, (i + 1) * step, 0}, 0.3 * step + 0.02 * height, i, 0});
  }
  return c;
}

ProcCharacter scaled(ProcCharacter c, double s) {
  for (ProcJoint& j : c.joints) j.local.translation = j.local.translation * s;
  for (ProcPart& p : c.parts) {
    p.from = p.from * s;
    p.to = p.to * s;
    p.radius *= s;
  }
  return c;
}

}  // namespace charmix::testing
