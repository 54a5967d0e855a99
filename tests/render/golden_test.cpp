// Golden images (OpenImageIO testsuite style): each tests/golden/<case>/ holds scene.yaml,
// the input (or it is made here), reference.exr and thresholds.json with warn/fail limits on
// the RGBA RMSE, the largest channel error and silhouette disagreement. Never byte equality:
// other CPUs (Embree's ISA paths, FMA) may flip the odd edge sample.
// Regenerate with CHARMIX_UPDATE_GOLDEN=1 ./render_tests --gtest_filter='Golden*' and look at
// the reference.png written beside each reference.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>

#include "io/exr_file.h"
#include "render/render_stage.h"
#include "render/scene_config.h"
#include "testkit/temp_dir.h"
#include "vdb_fixtures.h"

namespace charmix {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

struct Difference {
  double rmse = 0, maxError = 0, silhouette = 0;  ///< silhouette: fraction of pixels
};

Difference compare(const ExrFrame& a, const ExrFrame& b) {
  Difference d;
  size_t n = size_t(a.width) * a.height, mismatched = 0;
  double sum = 0;
  for (size_t i = 0; i < n * 4; ++i) {
    double e = a.rgba[i] - b.rgba[i];
    sum += e * e;
    d.maxError = std::max(d.maxError, std::fabs(e));
  }
  for (size_t i = 0; i < n; ++i) mismatched += (a.rgba[i * 4 + 3] > 0) != (b.rgba[i * 4 + 3] > 0);
  d.rmse = std::sqrt(sum / (n * 4));
  d.silhouette = double(mismatched) / n;
  return d;
}

struct Limits {
  nlohmann::json json;
  double warn(const char* metric) const { return json.at(metric).at("warn"); }
  double fail(const char* metric) const { return json.at(metric).at("fail"); }
};

fs::path caseDir(const std::string& name) { return fs::path(CHARMIX_GOLDEN_DIR) / name; }

Limits limitsOf(const std::string& name) {
  std::ifstream in(caseDir(name) / "thresholds.json");
  return {nlohmann::json::parse(in)};
}

// Renders case `name` (optionally changed by `tweak`) and compares it with its reference.
Difference renderCase(const std::string& name, const std::string& input,
                      const std::function<void(RenderSettings&)>& tweak = {}) {
  TempDir dir;
  RenderSettings s;
  applySceneConfig((caseDir(name) / "scene.yaml").string(), s);
  s.input = input.empty() ? (caseDir(name) / "input.ply").string() : input;
  s.output = dir.file("frame.exr");
  const bool update = !tweak && std::getenv("CHARMIX_UPDATE_GOLDEN") != nullptr;
  if (update) s.preview = (caseDir(name) / "reference.png").string();
  if (tweak) tweak(s);
  runRender(s);
  ExrFrame got = readExr(s.output);
  if (update)
    fs::copy_file(s.output, caseDir(name) / "reference.exr", fs::copy_options::overwrite_existing);
  ExrFrame want = readExr((caseDir(name) / "reference.exr").string());
  EXPECT_EQ(got.width, want.width);
  EXPECT_EQ(got.height, want.height);
  if (got.width != want.width || got.height != want.height) return {1e9, 1e9, 1};
  return compare(got, want);
}

// The golden check proper: warn above `warn`, fail above `fail`.
void expectMatchesReference(const std::string& name, const Difference& d) {
  Limits limits = limitsOf(name);
  std::printf("golden %s: rmse %.5g, max %.5g, silhouette %.5g\n", name.c_str(), d.rmse,
              d.maxError, d.silhouette);
  auto check = [&](const char* metric, double value) {
    ::testing::Test::RecordProperty(name + "." + metric, std::to_string(value));
    if (value > limits.warn(metric) && value <= limits.fail(metric))
      std::printf("[ WARNING  ] golden %s: %s %.5g above warn %.5g (fail %.5g)\n", name.c_str(),
                  metric, value, limits.warn(metric), limits.fail(metric));
    EXPECT_LE(value, limits.fail(metric)) << "golden " << name << ": " << metric;
  };
  check("rmse", d.rmse);
  check("max_error", d.maxError);
  check("silhouette", d.silhouette);
}

std::string sphereInput(const TempDir& dir) {
  testing::writeLevelSetSphere(dir.file("sphere.vdb"), {0, 1, 0}, 1.0, 0.04);
  return dir.file("sphere.vdb");
}

TEST(Golden, ProceduralLevelSetSphereInClay) {
  TempDir dir;
  expectMatchesReference("sphere_clay", renderCase("sphere_clay", sphereInput(dir)));
}

TEST(Golden, FoxColouredByParts) { expectMatchesReference("fox_parts", renderCase("fox_parts", "")); }

// The thresholds are calibrated, not arbitrary: another seed (every sample moves, as a
// different CPU's rounding might move a few) stays within them, while a real change of the
// picture (the sun a little lower, the camera a little closer) fails them.
TEST(Golden, ThresholdsAcceptNoiseAndRejectRealChanges) {
  Difference noise = renderCase("fox_parts", "", [](RenderSettings& s) { s.options.seed += 1; });
  Limits limits = limitsOf("fox_parts");
  std::printf("fox_parts, other seed: rmse %.5g, max %.5g, silhouette %.5g\n", noise.rmse,
              noise.maxError, noise.silhouette);
  EXPECT_LE(noise.rmse, limits.fail("rmse"));
  EXPECT_LE(noise.maxError, limits.fail("max_error"));
  EXPECT_LE(noise.silhouette, limits.fail("silhouette"));

  Difference light = renderCase("fox_parts", "", [](RenderSettings& s) {
    s.lighting.sunDirection = normalize(s.lighting.sunDirection + Vec3{0, -0.25, 0});
  });
  Difference camera = renderCase("fox_parts", "", [](RenderSettings& s) {
    s.camera.position = s.camera.lookAt + (s.camera.position - s.camera.lookAt) * 0.95;
  });
  std::printf("fox_parts, lower sun: rmse %.5g; closer camera: rmse %.5g, silhouette %.5g\n",
              light.rmse, camera.rmse, camera.silhouette);
  EXPECT_GT(light.rmse, limits.fail("rmse"));
  EXPECT_GT(camera.silhouette, limits.fail("silhouette"));
}

}  // namespace
}  // namespace charmix
