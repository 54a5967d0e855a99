#include "shot/shot_file.h"

#include <gtest/gtest.h>

#include "core/errors.h"
#include "testkit/temp_dir.h"

namespace charmix {
namespace {

using testing::readText;
using testing::TempDir;
using testing::writeText;

// A shot folder with stand-in character files: loadShot checks that inputs exist, the
// stages check what is in them.
class ShotFile : public ::testing::Test {
 protected:
  void SetUp() override {
    writeText(dir.file("a.glb"), "x");
    writeText(dir.file("b.gltf"), "{}");
  }
  std::string write(const std::string& body) {
    std::string p = dir.file("shot.yaml");
    writeText(p, body);
    return p;
  }
  // The error's text for a shot whose base is `base` (lines 1-6) followed by `extra`.
  std::string errorOf(const std::string& extra, const std::vector<std::string>& overrides = {}) {
    std::string p = write(base + extra);
    try {
      loadShot(p, overrides);
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
      return e.what();
    }
    ADD_FAILURE() << "no error for:\n" << extra;
    return "";
  }
  TempDir dir;
  const std::string base =
      "version: 1\n"
      "name: test_shot\n"
      "source: a.glb\n"
      "target: b.gltf\n"
      "frames: {start: 0, end: 4}\n"
      "animation: {clip: 'source:#0'}\n";
};

TEST_F(ShotFile, ReadsAMinimalShotWithDefaults) {
  Shot s = loadShot(write(base));
  EXPECT_EQ(s.name, "test_shot");
  EXPECT_EQ(s.source, dir.file("a.glb"));  // relative to the shot's folder
  EXPECT_TRUE(s.correspondence.empty());
  EXPECT_EQ(s.clip, "source:#0");
  EXPECT_EQ(s.frameStart, 0);
  EXPECT_EQ(s.frameEnd, 4);
  EXPECT_EQ(s.voxelResolution, 128);
  EXPECT_EQ(s.output, "renders/test_shot/beauty.####.exr");
  EXPECT_EQ(s.framePath(12), "renders/test_shot/beauty.0012.exr");
  EXPECT_EQ(s.camera.kind, ShotCamera::Auto);
}

TEST_F(ShotFile, ReadsEveryKey) {
  writeText(dir.file("corr.json"), "{}");
  writeText(dir.file("anim.glb"), "x");
  Shot s = loadShot(
      write("version: 1\nname: full\nsource: a.glb\ntarget: b.gltf\ncorrespondence: corr.json\n"
            "animation: {clip: 'rig:anim.glb:Run', loop: false, fps: 24, root_motion: remove}\n"
            "frames: {start: 2, end: 9}\nt: {keys: [[2, 0, smoothstep], [9, 1]]}\n"
            "voxel: {resolution: 64}\nblend: {mode: rigid, voxel_size: 0.01}\n"
            "camera: {position: [0, 1, 5], look_at: [0, 1, 0], fov: 40}\n"
            "render: {width: 320, height: 180, spp: 4, material: clay, preview: true}\n"
            "output: renders/out/f.##.exr\n"));
  EXPECT_EQ(s.correspondence, dir.file("corr.json"));
  EXPECT_EQ(s.clip, "rig:" + dir.file("anim.glb") + ":Run");
  EXPECT_EQ(s.clipFile, dir.file("anim.glb"));
  EXPECT_FALSE(s.loop);
  EXPECT_EQ(s.fps, 24);
  EXPECT_EQ(s.rootMotion, "remove");
  EXPECT_EQ(s.t.keys().size(), 2u);
  EXPECT_EQ(s.t.keys()[0].interp, TInterp::Smoothstep);
  EXPECT_EQ(s.camera.kind, ShotCamera::Fixed);
  EXPECT_EQ(s.camera.position[2], 5);
  EXPECT_EQ(s.camera.fov, 40);
  EXPECT_EQ(s.width, 320);
  EXPECT_EQ(s.material, "clay");
  EXPECT_TRUE(s.preview);
  EXPECT_EQ(s.framePath(7), "renders/out/f.07.exr");
  EXPECT_EQ(s.framePath(7, ".png"), "renders/out/f.07.png");
}

TEST_F(ShotFile, SetOverridesAreValidatedLikeTheFile) {
  Shot s =
      loadShot(write(base + "render: {spp: 64}\n"), {"render.spp=4", "camera={turntable: 24}"});
  EXPECT_EQ(s.spp, 4);
  EXPECT_EQ(s.camera.kind, ShotCamera::Turntable);
  EXPECT_EQ(s.camera.turntableFrames, 24);
  s = loadShot(write(base), {"voxel.resolution=48"});  // creates the missing map
  EXPECT_EQ(s.voxelResolution, 48);
}

TEST_F(ShotFile, UnknownKeyNamesItsPathAndLine) {
  std::string e = errorOf("render:\n  width: 10\n  samples: 4\n");
  EXPECT_NE(e.find("render.samples (line 9): unknown key"), std::string::npos) << e;
  e = errorOf("camrea: auto\n");
  EXPECT_NE(e.find("camrea (line 7): unknown key"), std::string::npos) << e;
}

TEST_F(ShotFile, WrongTypeNamesWhatWasExpected) {
  std::string e = errorOf("render: {spp: lots}\n");
  EXPECT_NE(e.find("render.spp (line 7): expected a whole number, got 'lots'"), std::string::npos)
      << e;
  e = errorOf("voxel: 48\n");
  EXPECT_NE(e.find("voxel (line 7): expected a map"), std::string::npos) << e;
  e = errorOf("camera: {position: [0, 1], look_at: [0, 0, 0]}\n");
  EXPECT_NE(e.find("camera.position (line 7): expected [x, y, z]"), std::string::npos) << e;
}

TEST_F(ShotFile, MissingFileNamesTheKeyAndWhereItLooked) {
  std::string p =
      write("version: 1\nname: x\nsource: nope.glb\ntarget: b.gltf\nframes: {end: 1}\n");
  try {
    loadShot(p);
    FAIL();
  } catch (const InputError& e) {
    std::string m = e.what();
    EXPECT_NE(m.find("source (line 3): no such file: nope.glb"), std::string::npos) << m;
    EXPECT_NE(m.find(dir.file("nope.glb")), std::string::npos) << m;
  }
  std::string e = errorOf("correspondence: missing.json\n");
  EXPECT_NE(e.find("correspondence (line 7): no such file"), std::string::npos) << e;
  e = errorOf("", {"animation.clip=rig:absent.glb:Walk"});
  EXPECT_NE(e.find("animation.clip (from --set): no such file: absent.glb"), std::string::npos)
      << e;
}

TEST_F(ShotFile, RejectsOtherVersionsAndAShotWithoutOne) {
  std::string p = write("version: 2\nname: x\n");
  EXPECT_THROW(loadShot(p), InputError);
  try {
    loadShot(p);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("version (line 1): unsupported shot version '2'"),
              std::string::npos)
        << e.what();
  }
  p = write("name: x\nsource: a.glb\n");
  try {
    loadShot(p);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("version (line 1): missing"), std::string::npos)
        << e.what();
  }
}

TEST_F(ShotFile, BadTInterpolationListsTheChoices) {
  std::string e = errorOf("t:\n  keys:\n    - [0, 0, linear]\n    - [4, 1, cubic]\n");
  EXPECT_NE(
      e.find("t.keys[1][2] (line 10): unknown interpolation 'cubic' (linear, smoothstep or hold)"),
      std::string::npos)
      << e;
  e = errorOf("t: {keys: [[3, 0], [1, 1]]}\n");
  EXPECT_NE(e.find("t.keys[1][0] (line 7): frame 1 does not follow"), std::string::npos) << e;
  e = errorOf("t: 1.5\n");
  EXPECT_NE(e.find("t (line 7): 1.5 is outside [0, 1]"), std::string::npos) << e;
}

TEST_F(ShotFile, BadSetSaysItCameFromTheCommandLine) {
  std::string e = errorOf("", {"render.spp=many"});
  EXPECT_NE(e.find("render.spp (from --set): expected a whole number, got 'many'"),
            std::string::npos)
      << e;
  e = errorOf("", {"render.colour=red"});
  EXPECT_NE(e.find("render.colour (from --set): unknown key"), std::string::npos) << e;
  e = errorOf("", {"render.spp"});
  EXPECT_NE(e.find("--set render.spp: expected KEY.PATH=VALUE"), std::string::npos) << e;
  e = errorOf("camera: auto\n", {"camera.azimuth=10"});
  EXPECT_NE(e.find("--set camera.azimuth: camera is not a map"), std::string::npos) << e;
}

TEST_F(ShotFile, RejectsMissingKeysBadNamesClipsAndCameras) {
  try {
    loadShot(write("version: 1\nname: x\nsource: a.glb\nframes: {end: 1}\n"));
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("target (line 1): missing (required)"), std::string::npos)
        << e.what();
  }
  EXPECT_NE(
      errorOf("", {"name=my shot"}).find("name (from --set): 'my shot' must be letters, digits"),
      std::string::npos);
  std::string e = errorOf("", {"animation.clip=Run"});
  EXPECT_NE(e.find("animation.clip (from --set): expected source:NAME, source:#N"),
            std::string::npos)
      << e;
  e = errorOf("camera: {turntable: 24, position: [0, 1, 5], look_at: [0, 1, 0]}\n");
  EXPECT_NE(e.find("camera (line 7): position/look_at/fov (a fixed camera) cannot be combined"),
            std::string::npos)
      << e;
  writeText(dir.file("corr.json"), "{}");
  writeText(dir.file("edits.json"), "{}");
  e = errorOf("correspondence: corr.json\nedits: edits.json\n");
  EXPECT_NE(e.find("edits (line 8): edits apply to an automatic correspondence"), std::string::npos)
      << e;
  e = errorOf("correspondence: corr.json\nrepair: true\n");
  EXPECT_NE(e.find("repair (line 8): repairs apply to an automatic correspondence"),
            std::string::npos)
      << e;
  e = errorOf("repair: sometimes\n");
  EXPECT_NE(e.find("repair (line 7)"), std::string::npos) << e;
}

TEST_F(ShotFile, RejectsOtherMistakes) {
  try {
    loadShot(
        write("version: 1\nname: x\nsource: a.glb\ntarget: b.gltf\nframes: {start: 5, end: 2}\n"));
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frames.end (line 5): 2 is before frames.start 5"),
              std::string::npos)
        << e.what();
  }
  EXPECT_NE(errorOf("camera: orbit\n").find("camera (line 7): expected auto or a map"),
            std::string::npos);
  EXPECT_NE(errorOf("output: renders/x/beauty.exr\n").find("output (line 7): needs one run of '#'"),
            std::string::npos);
  EXPECT_NE(
      errorOf("blend: {mode: magic}\n").find("blend.mode (line 7): 'magic' is not a blend mode"),
      std::string::npos);
  EXPECT_NE(errorOf("render: {material: chrome}\n")
                .find("render.material (line 7): expected clay, parts or albedo"),
            std::string::npos);
  std::string p = write("version: 1\nname: x\nsource: [a.glb\n");
  try {
    loadShot(p);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("YAML syntax error"), std::string::npos) << e.what();
  }
}

TEST_F(ShotFile, TKeysLieWithinTheFrames) {
  // A key outside the frames would be cut: the rendered curve would not be the written one.
  std::string e = errorOf("t: {keys: [[0, 0], [6, 1]]}\n");
  EXPECT_NE(e.find("t.keys[1][0] (line 7): frame 6 is past frames.end 4"), std::string::npos) << e;
  e = errorOf("t:\n  keys:\n    - [-2, 0]\n    - [4, 1]\n");
  EXPECT_NE(e.find("t.keys[0][0] (line 9): frame -2 is before frames.start 0"), std::string::npos)
      << e;
  // Shortening the shot from the command line leaves the file's last key outside it.
  e = errorOf("t: {keys: [[0, 0], [4, 1]]}\n", {"frames.end=3"});
  EXPECT_NE(e.find("t.keys[1][0] (line 7): frame 4 is past frames.end 3"), std::string::npos) << e;
  EXPECT_EQ(loadShot(write(base + "t: {keys: [[0, 0], [4, 1]]}\n")).t.keys().size(), 2u);
}

// checkShotClips reads the bundled characters' clips, as the pose stage will.
class ShotClips : public ShotFile {
 protected:
  const std::string chars = std::string(CHARMIX_TEST_DATA) + "/characters";
  const std::string horse =
      chars + "/quaternius_horse/Horse.gltf";  // Jump, WalkSlow, Death, Walk, Idle
  const std::string knight = chars + "/kaykit_knight/Knight.glb";  // no clips
  const std::string cesium = chars + "/cesium_man/CesiumMan.glb";  // one unnamed clip, 1.96 s
  std::string shot(const std::string& source, const std::string& target,
                   const std::string& animation, const std::string& frames = "{start: 0, end: 4}") {
    return write("version: 1\nname: clips\nsource: " + source + "\ntarget: " + target +
                 "\nframes: " + frames + "\nanimation: " + animation + "\n");
  }
  std::string errorOf(const std::string& path, const std::vector<std::string>& overrides = {}) {
    try {
      checkShotClips(loadShot(path, overrides));
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path + ": "), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
      return e.what();
    }
    ADD_FAILURE() << "no error for " << readText(path);
    return "";
  }
};

TEST_F(ShotClips, AClipTheCharacterLacksIsRefusedWithTheClipsItHas) {
  std::string e = errorOf(shot(horse, cesium, "{clip: 'source:Run'}"));
  EXPECT_NE(e.find("animation.clip (line 6): 'source:Run': the source Horse.gltf has no clip 'Run' "
                   "(has: Jump, WalkSlow, Death, Walk, Idle)"),
            std::string::npos)
      << e;
  e = errorOf(shot(horse, cesium, "{clip: 'target:#1'}"));
  EXPECT_NE(
      e.find("animation.clip (line 6): 'target:#1': the target CesiumMan.glb has no clip '#1' "
             "(has: #0)"),
      std::string::npos)
      << e;
  e = errorOf(shot(horse, cesium, "{clip: 'source:Walk'}"), {"animation.clip=source:walk"});
  EXPECT_NE(e.find("animation.clip (from --set): 'source:walk'"), std::string::npos) << e;
  // The same names and indices the pose stage takes.
  EXPECT_NO_THROW(checkShotClips(loadShot(shot(horse, cesium, "{clip: 'source:Walk'}"))));
  EXPECT_NO_THROW(checkShotClips(loadShot(shot(horse, cesium, "{clip: 'source:#4'}"))));
  EXPECT_NO_THROW(checkShotClips(loadShot(shot(horse, cesium, "{clip: 'target:#0'}"))));
  EXPECT_NO_THROW(checkShotClips(loadShot(shot(horse, knight, "{loop: false}"))));  // rest pose
}

TEST_F(ShotClips, AClipOfACharacterWithoutClipsIsRefused) {
  std::string e = errorOf(shot(horse, knight, "{clip: 'target:Walk'}"));
  EXPECT_NE(e.find("animation.clip (line 6): 'target:Walk': the target Knight.glb has no clips"),
            std::string::npos)
      << e;
  // A rig file: its clips, the first without a name.
  e = errorOf(shot(horse, cesium, "{clip: 'rig:" + knight + "'}"));
  EXPECT_NE(
      e.find("animation.clip (line 6): 'rig:" + knight + "': the rig file Knight.glb has no clips"),
      std::string::npos)
      << e;
  e = errorOf(shot(horse, cesium, "{clip: 'rig:" + horse + ":Gallop'}"));
  EXPECT_NE(e.find("the rig file Horse.gltf has no clip 'Gallop'"), std::string::npos) << e;
  EXPECT_NO_THROW(
      checkShotClips(loadShot(shot(horse, cesium, "{clip: 'rig:" + horse + ":Idle'}"))));
  EXPECT_NO_THROW(checkShotClips(loadShot(shot(horse, cesium, "{clip: 'rig:" + horse + "'}"))));
}

TEST_F(ShotClips, WithoutLoopAFramePastTheClipsEndIsRefused) {
  // CesiumMan's walk is 1.96 s: frame 58 at 30 fps (1.93 s) is in it, frame 60 (2 s) is not.
  EXPECT_NO_THROW(checkShotClips(
      loadShot(shot(cesium, horse, "{clip: 'source:#0', loop: false}", "{start: 0, end: 58}"))));
  std::string e =
      errorOf(shot(cesium, horse, "{clip: 'source:#0', loop: false}", "{start: 0, end: 60}"));
  EXPECT_NE(e.find("frames.end (line 5): frame 60 at 30 fps is 2 s, past the end of the source "
                   "CesiumMan.glb's clip '#0'"),
            std::string::npos)
      << e;
  e = errorOf(shot(cesium, horse, "{clip: 'source:#0', loop: false,\n  hold_frame: 90}"));
  EXPECT_NE(e.find("animation.hold_frame (line 7): frame 90 at 30 fps is 3 s"), std::string::npos)
      << e;
  // Looped, any frame is in the clip.
  EXPECT_NO_THROW(
      checkShotClips(loadShot(shot(cesium, horse, "{clip: 'source:#0'}", "{start: 0, end: 60}"))));
}

}  // namespace
}  // namespace charmix
