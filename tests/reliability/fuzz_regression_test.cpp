// The fuzz targets' inputs as regression tests: every seed (fuzz/corpus/<target>/) and
// every input a fuzzer once crashed on (tests/reliability/fuzz_regressions/<target>/)
// goes through the same reader, which must return or throw a typed input error; under
// the sanitizer build this also checks them for memory errors and undefined behaviour.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <functional>
#include <map>

#include "core/errors.h"
#include "io/correspondence_json.h"
#include "io/gltf_reader.h"
#include "io/pose_json.h"
#include "io/rig_json.h"
#include "io/rignet_reader.h"
#include "io/unified_json.h"
#include "shot/shot_file.h"
#include "testkit/temp_dir.h"

namespace charmix {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

const std::string kRepo = std::string(CHARMIX_TEST_DATA) + "/../..";

/// Feeds `bytes` to one reader the way its fuzz target does (fuzz/fuzz_*.cpp).
void readAs(const std::string& target, const std::string& bytes, const TempDir& d) {
  auto put = [&](const std::string& name, const std::string& text) {
    testing::writeText(d.file(name), text);
    return d.file(name);
  };
  if (target == "gltf") {
    readGltfCharacter(put(bytes.rfind("glTF", 0) == 0 ? "in.glb" : "in.gltf", bytes), true);
  } else if (target == "rignet") {
    const std::string sep = "----rig----\n";
    const size_t at = bytes.find(sep);
    put("in_rig.txt", at == std::string::npos ? "" : bytes.substr(at + sep.size()));
    readRignetCharacter(put("in.obj", at == std::string::npos ? bytes : bytes.substr(0, at)));
  } else if (target == "rig_json") {
    readRigJson(put("rig.json", bytes));
  } else if (target == "correspondence_json") {
    readCorrespondenceJson(put("correspondence.json", bytes));
  } else if (target == "unified_json") {
    readUnifiedJson(put("unified.json", bytes));
  } else if (target == "pose_json") {
    readPoseJson(put("pose.json", bytes));
  } else if (target == "shot_yaml") {
    put("a.glb", "glTF");
    put("b.glb", "glTF");
    loadShot(put("shot.yaml", bytes));
  } else {
    FAIL() << "unknown fuzz target " << target;
  }
}

/// Every input file under `root`/<target>/, by target.
std::map<std::string, std::vector<std::string>> inputs(const std::string& root) {
  std::map<std::string, std::vector<std::string>> found;
  std::error_code ec;
  if (!fs::is_directory(root, ec)) return found;
  for (const auto& t : fs::directory_iterator(root))
    if (t.is_directory())
      for (const auto& f : fs::directory_iterator(t.path()))
        if (f.is_regular_file()) found[t.path().filename().string()].push_back(f.path().string());
  return found;
}

void expectReadersHold(const std::string& root, size_t atLeast) {
  size_t n = 0;
  for (const auto& [target, files] : inputs(root))
    for (const std::string& f : files) {
      TempDir d;
      ++n;
      try {
        readAs(target, testing::readText(f), d);
      } catch (const InputError&) {
      } catch (const ConfigError&) {
      } catch (const std::exception& e) {
        ADD_FAILURE() << target << " on " << f << ": untyped exception: " << e.what();
      }
    }
  EXPECT_GE(n, atLeast) << root;
}

TEST(FuzzInputs, SeedCorpusReadsOrFailsCleanly) { expectReadersHold(kRepo + "/fuzz/corpus", 7); }

TEST(FuzzInputs, PastFindingsReadOrFailCleanly) {
  expectReadersHold(kRepo + "/tests/reliability/fuzz_regressions", 0);
}

}  // namespace
}  // namespace charmix
