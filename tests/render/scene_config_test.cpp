// YAML scene files: every key lands in its setting; mistakes name the key and the line.
#include <gtest/gtest.h>

#include "core/errors.h"
#include "render/scene_config.h"
#include "testkit/temp_dir.h"

namespace charmix {
namespace {

using testing::TempDir;

TEST(SceneConfig, ReadsEveryKey) {
  TempDir dir;
  testing::writeText(dir.file("shot.yaml"),
                     "version: 1\n"
                     "image: {width: 320, height: 200, spp: 4, seed: 9, threads: 1}\n"
                     "material: parts\n"
                     "camera: {position: [1, 2, 3], look_at: [0, 1, 0], fov: 45}\n"
                     "sun: {direction: [0, 2, 0], angle: 1, intensity: 3, color: [1, 1, 1]}\n"
                     "sky: {intensity: 0.5, environment: studio.hdr, rotation: 90}\n"
                     "ground: {enabled: false, albedo: 0.2}\n"
                     "frame: 12\nt: 0.5\nsource: fox\ntarget: cesium_man\n");
  RenderSettings s;
  applySceneConfig(dir.file("shot.yaml"), s);
  EXPECT_EQ(s.options.width, 320);
  EXPECT_EQ(s.options.height, 200);
  EXPECT_EQ(s.options.samplesPerPixel, 4);
  EXPECT_EQ(s.options.seed, 9u);
  EXPECT_EQ(s.options.material, Material::Parts);
  EXPECT_EQ(s.camera.mode, CameraSpec::Mode::Pinhole);  // a position implies a pinhole
  EXPECT_EQ(s.camera.position.z, 3);
  EXPECT_EQ(s.camera.fov, 45);
  EXPECT_NEAR(s.lighting.sunDirection.y, 1, 1e-12);  // normalised
  EXPECT_EQ(s.lighting.environment, dir.file("studio.hdr"));  // relative to the YAML
  EXPECT_FALSE(s.lighting.ground);
  EXPECT_EQ(s.frame, 12);
  EXPECT_EQ(s.target, "cesium_man");
}

TEST(SceneConfig, TurntableKeepsDefaultsItDoesNotSet) {
  TempDir dir;
  testing::writeText(dir.file("t.yaml"), "version: 1\ncamera: {mode: turntable, frames: 24}\n");
  RenderSettings s;
  applySceneConfig(dir.file("t.yaml"), s);
  EXPECT_EQ(s.camera.mode, CameraSpec::Mode::Turntable);
  EXPECT_EQ(s.camera.frames, 24);
  EXPECT_EQ(s.options.width, RenderOptions{}.width);
}

void expectError(const std::string& yaml, const std::string& field, const std::string& text) {
  TempDir dir;
  testing::writeText(dir.file("bad.yaml"), yaml);
  RenderSettings s;
  try {
    applySceneConfig(dir.file("bad.yaml"), s);
    FAIL() << "accepted:\n" << yaml;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir.file("bad.yaml"));
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

TEST(SceneConfig, RejectsMistakesNamingKeyAndLine) {
  expectError("image: {width: 3}\n", "version", "missing");
  expectError("version: 1\nlights: {}\n", "lights", "unknown key (line 2)");
  expectError("version: 1\nimage:\n  width: -4\n", "image.width", "line 3");
  expectError("version: 1\nmaterial: chrome\n", "material", "clay, parts or albedo");
  expectError("version: 1\ncamera: {mode: pinhole, position: [0, 0, 1]}\n", "camera", "look_at");
  expectError("version: 1\nsun: {direction: [0, 0]}\n", "sun.direction", "[x, y, z]");
  expectError("version: 1\nimage: {spp: many}\n", "image.spp", "number");
  expectError("version: 1\nimage: [\n", "", "syntax");
}

}  // namespace
}  // namespace charmix
