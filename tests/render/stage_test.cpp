// charmix-render as a user runs it: bad input gives one line naming the file and field,
// exit 2 (bad input) or 4 (write failed), and no EXR, not even a temporary one.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "io/exr_file.h"
#include "io/ply.h"
#include "io/rig_json.h"
#include "testkit/temp_dir.h"
#include "vdb_fixtures.h"

namespace charmix {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

const std::string kRender = std::string(CHARMIX_BIN_DIR) + "/charmix-render";
const std::string kFox = std::string(CHARMIX_GOLDEN_DIR) + "/fox_parts/input.ply";

struct Outcome {
  int code;
  std::string out, err;
};

Outcome render(const std::string& args) {
  Outcome o;
  o.code = testing::runCommand(kRender + " " + args, &o.out, &o.err);
  return o;
}

// Exit code, a single line naming `file` and `field`, and an output folder with no EXR.
void expectRejected(const Outcome& o, int code, const std::string& file, const std::string& field,
                    const TempDir& dir) {
  EXPECT_EQ(o.code, code) << o.err;
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
  EXPECT_NE(o.err.find(file), std::string::npos) << o.err;
  EXPECT_NE(o.err.find(field), std::string::npos) << o.err;
  for (const auto& e : fs::recursive_directory_iterator(dir.path()))
    if (e.is_regular_file()) {
      EXPECT_NE(e.path().extension(), ".exr") << e.path();
    }
}

TEST(RenderStage, WritesAFrameFromALevelSet) {
  TempDir dir;
  testing::writeLevelSetSphere(dir.file("s.vdb"), {0, 1, 0}, 1, 0.1);
  Outcome o = render("'" + dir.file("s.vdb") + "' -o '" + dir.file("f.####.exr") +
                     "' --width 48 --height 32 --spp 4 --frame 7 --t 0.25 --source fox --target "
                     "cesium_man --quiet --report '" + dir.file("r.json") + "'");
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_NE(testing::readText(dir.file("r.json")).find("\"triangles\""), std::string::npos);
  EXPECT_TRUE(o.out.empty());
  ExrFrame f = readExr(dir.file("f.0007.exr"));
  EXPECT_EQ(f.frame, 7);
  EXPECT_DOUBLE_EQ(f.t, 0.25);
  EXPECT_EQ(f.source, "fox");
  EXPECT_EQ(f.rgba[((16 * 48) + 24) * 4 + 3], 1.f);  // auto framing puts the sphere centre in view
  // The header's worldToNDC takes the sphere centre (where the camera looks) to mid-image,
  // and worldToCamera puts it straight ahead.
  const Mat4& m = f.worldToNdc;
  double x = m.m[1][0] + m.m[3][0], y = m.m[1][1] + m.m[3][1], w = m.m[1][3] + m.m[3][3];
  EXPECT_NEAR(x / w, 0.5, 0.01);
  EXPECT_NEAR(y / w, 0.5, 0.01);
  Vec3 ahead = transformPoint(f.worldToCamera, {0, 1, 0});
  EXPECT_NEAR(ahead.x, 0, 0.01);
  EXPECT_GT(ahead.z, 1);
}

TEST(RenderStage, RejectsAnEmptyLevelSet) {
  TempDir dir;
  testing::writeEmptyLevelSet(dir.file("empty.vdb"));
  expectRejected(render("'" + dir.file("empty.vdb") + "' -o '" + dir.file("f.exr") + "'"), 2,
                 "empty.vdb", "grid surface", dir);
}

TEST(RenderStage, RejectsAMeshWithNaNs) {
  TempDir dir;
  // Binary little-endian, as charmix writes PLY; vertex 1 has a NaN y.
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float "
      "y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const float xyz[9] = {0, 0, 0, 1, std::nanf(""), 0, 0, 1, 0};
  ply.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
  const unsigned char count = 3;
  const int face[3] = {0, 1, 2};
  ply.append(reinterpret_cast<const char*>(&count), 1);
  ply.append(reinterpret_cast<const char*>(face), sizeof face);
  testing::writeText(dir.file("nan.ply"), ply);
  expectRejected(render("'" + dir.file("nan.ply") + "' -o '" + dir.file("f.exr") + "'"), 2,
                 "nan.ply", "vertex[1]", dir);
}

TEST(RenderStage, RejectsAZeroSizeImageFromFlagsOrYaml) {
  TempDir dir;
  expectRejected(render("'" + kFox + "' -o '" + dir.file("f.exr") + "' --width 0"), 2, "--width",
                 "0", dir);
  testing::writeText(dir.file("cam.yaml"), "version: 1\nimage:\n  width: 64\n  height: 0\n");
  expectRejected(render("'" + kFox + "' -o '" + dir.file("f.exr") + "' --config '" +
                        dir.file("cam.yaml") + "'"),
                 2, "cam.yaml", "image.height", dir);
}

TEST(RenderStage, RejectsUnknownYamlKeysWithTheirPath) {
  TempDir dir;
  testing::writeText(dir.file("cam.yaml"), "version: 1\ncamera:\n  fovv: 30\n");
  Outcome o = render("'" + kFox + "' -o '" + dir.file("f.exr") + "' --config '" +
                     dir.file("cam.yaml") + "'");
  expectRejected(o, 2, "cam.yaml", "camera.fovv", dir);
  EXPECT_NE(o.err.find("line 3"), std::string::npos) << o.err;
}

TEST(RenderStage, UnwritableOutputFailsWithExitFourBeforeRendering) {
  TempDir dir;
  expectRejected(render("'" + kFox + "' -o '" + dir.file("no/such/folder/f.exr") + "'"), 4,
                 "no/such/folder/f.exr", "folder", dir);
  fs::create_directory(dir.file("taken.exr"));
  expectRejected(render("'" + kFox + "' -o '" + dir.file("taken.exr") + "'"), 4, "taken.exr",
                 "folder", dir);
}

TEST(RenderStage, RejectsConflictingCameraFlags) {
  TempDir dir;
  Outcome o = render("'" + kFox + "' -o '" + dir.file("f.exr") +
                     "' --camera-position 0,0,100 --look-at 0,0,0 --turntable 24");
  expectRejected(o, 2, "--camera-position", "--turntable", dir);
}

}  // namespace
}  // namespace charmix

namespace charmix {
namespace {

const std::string kScripts = std::string(CHARMIX_GOLDEN_DIR) + "/../../scripts";

TEST(RenderScripts, SequenceBecomesAnMp4AndALabelledSheet) {
  TempDir dir;
  std::string err;
  for (int frame : {0, 1, 2})
    ASSERT_EQ(testing::runCommand(kRender + " '" + kFox + "' -o '" + dir.file("f.####.exr") +
                                      "' --turntable 3 --frame " + std::to_string(frame) +
                                      " --width 64 --height 36 --spp 1 --quiet",
                                  nullptr, &err),
              0)
        << err;
  const std::string frames = dir.file("f.0000.exr") + "' '" + dir.file("f.0001.exr") + "' '" +
                             dir.file("f.0002.exr");
  ASSERT_EQ(testing::runCommand(kScripts + "/contact-sheet --columns 3 --width 64 -l first '" +
                                    frames + "' -o '" + dir.file("sheet.png") + "'",
                                nullptr, &err),
            0)
      << err;
  EXPECT_TRUE(fs::exists(dir.file("sheet.png")));
  if (testing::runCommand("command -v ffmpeg", nullptr, nullptr) != 0)
    GTEST_SKIP() << "ffmpeg not installed (scripts/setup installs it)";
  ASSERT_EQ(testing::runCommand(kScripts + "/exr-to-mp4 --fps 12 '" + dir.file("t.mp4") + "' '" +
                                    frames + "'",
                                nullptr, &err),
            0)
      << err;
  std::string out;
  ASSERT_EQ(testing::runCommand("ffprobe -v error -show_entries stream=nb_frames,r_frame_rate -of "
                                "csv=p=0 '" + dir.file("t.mp4") + "'",
                                &out, nullptr),
            0);
  EXPECT_NE(out.find("12/1"), std::string::npos) << out;
  EXPECT_NE(out.find(",3"), std::string::npos) << out;
}

// contact-sheet composites the shadow part as charmix-render's own preview does: one
// unlabelled tile equals the preview within one 8-bit step, though the shadow darkens the
// ground (a flat backdrop differed by up to 156 steps in 17 % of the pixels).
TEST(RenderScripts, ContactSheetCompositesTheShadowPart) {
  TempDir dir;
  std::string err;
  ASSERT_EQ(testing::runCommand(kRender + " '" + kFox + "' -o '" + dir.file("f.exr") + "' --preview '" +
                                    dir.file("p.png") + "' --width 64 --height 36 --spp 4 --quiet",
                                nullptr, &err),
            0)
      << err;
  ExrFrame f = readExr(dir.file("f.exr"));
  EXPECT_GT(*std::max_element(f.shadow.begin(), f.shadow.end()), 0.3f);
  ASSERT_EQ(testing::runCommand(kScripts + "/contact-sheet --columns 1 --width 64 -l ' ' '" + dir.file("f.exr") +
                                    "' -o '" + dir.file("sheet.png") + "'",
                                nullptr, &err),
            0)
      << err;
  auto pixels = [](const std::string& path) {
    auto in = OIIO::ImageInput::open(path);
    EXPECT_TRUE(in) << path;
    std::vector<unsigned char> px(size_t(in->spec().image_pixels()) * in->spec().nchannels);
    EXPECT_TRUE(in->read_image(0, 0, 0, in->spec().nchannels, OIIO::TypeDesc::UINT8, px.data()));
    return px;
  };
  std::vector<unsigned char> sheet = pixels(dir.file("sheet.png")), preview = pixels(dir.file("p.png"));
  ASSERT_EQ(sheet.size(), preview.size());
  int worst = 0;
  for (size_t i = 0; i < sheet.size(); ++i) worst = std::max(worst, std::abs(int(sheet[i]) - int(preview[i])));
  EXPECT_LE(worst, 1);
}

TEST(RenderScripts, TurntableOfALevelSet) {
  if (testing::runCommand("command -v ffmpeg", nullptr, nullptr) != 0)
    GTEST_SKIP() << "ffmpeg not installed (scripts/setup installs it)";
  TempDir dir;
  testing::writeLevelSetSphere(dir.file("blob.vdb"), {0, 1, 0}, 1, 0.1);
  std::string err;
  ASSERT_EQ(testing::runCommand("CHARMIX_RENDER='" + kRender + "' " + kScripts +
                                    "/turntable --frames 2 --size 48x28 --spp 1 '" +
                                    dir.file("blob.vdb") + "' '" + dir.file("tt") + "'",
                                nullptr, &err),
            0)
      << err;
  EXPECT_TRUE(fs::exists(dir.file("tt/turntable.0001.exr")));
  EXPECT_TRUE(fs::exists(dir.file("tt/turntable.mp4")));
}

}  // namespace
}  // namespace charmix

namespace charmix {
namespace {

const std::string kScriptsDir = std::string(CHARMIX_GOLDEN_DIR) + "/../../scripts";

/// The fox segmented into `dir`/fox (rig.json, rest.ply).
void segmentFox(TempDir& dir) {
  std::string err;
  ASSERT_EQ(testing::runCommand(std::string(CHARMIX_BIN_DIR) + "/charmix-segment '" +
                                    std::string(CHARMIX_TEST_DATA) + "/characters/fox/Fox.glb' -o '" +
                                    dir.file("fox") + "' --no-preview --quiet",
                                nullptr, &err),
            0)
      << err;
}

// The fox segmented, its labelled rest mesh rendered with --bones rig.json: the
// Cryptomatte manifest names exactly the rig's bones, every id in the frame decodes to
// one of them, and in pixels wholly inside one part the rank-0 id is that part's bone.
TEST(RenderStage, CryptomatteNamesTheBonesOfTheRig) {
  TempDir dir;
  segmentFox(dir);
  if (::testing::Test::HasFatalFailure()) return;
  Outcome o = render("'" + dir.file("fox/rest.ply") + "' -o '" + dir.file("f.exr") + "' --bones '" +
                     dir.file("fox/rig.json") + "' --width 96 --height 64 --spp 4 --quiet");
  ASSERT_EQ(o.code, 0) << o.err;
  ASSERT_TRUE(fs::exists(dir.file("f.rgba.exr")));
  ExrFrame f = readExr(dir.file("f.exr"));  // ids -> indices through the manifest's names
  std::vector<std::string> want;
  for (const Bone& b : readRigJson(dir.file("fox/rig.json")).skeleton.bones) want.push_back(b.name);
  EXPECT_EQ(f.partNames, want);
  int inside = 0, agree = 0, covered = 0;
  for (size_t i = 0; i < f.partId.size(); ++i) {
    const float* r = &f.partCoverage[i * 2 * kPartRanks];
    if (f.rgba[i * 4 + 3] > 0) ++covered;
    if (f.rgba[i * 4 + 3] == 1 && r[1] == 1) {
      ++inside;
      agree += r[0] == f.partId[i];
    }
  }
  std::printf("[ crypto ] fox: %zu bones, %d covered pixels, %d inside one part, rank 0 = partid in %d\n",
              want.size(), covered, inside, agree);
  EXPECT_GT(inside, covered / 2);
  EXPECT_EQ(agree, inside);

  // Blender 3.4 headless on the same frame: the Cryptomatte node's matte of the bone
  // covering most pixels is exactly the pixels where that bone has coverage.
  if (testing::runCommand("command -v blender", nullptr, nullptr) != 0)
    GTEST_SKIP() << "blender not installed (scripts/setup installs it)";
  std::vector<int> pixels(want.size(), 0);
  for (size_t i = 0; i < f.partId.size(); ++i)
    for (int k = 0; k < kPartRanks; ++k) {
      const float* r = &f.partCoverage[(i * kPartRanks + k) * 2];
      if (r[0] >= 0 && r[1] > 0) ++pixels[size_t(r[0])];
    }
  const size_t top = size_t(std::max_element(pixels.begin(), pixels.end()) - pixels.begin());
  std::string out, err;
  ASSERT_EQ(testing::runCommand("blender -b --factory-startup --python-exit-code 1 --python '" + kScriptsDir +
                                    "/blender-exr-check.py' -- '" + dir.file("f.exr") + "' '" +
                                    dir.file("f.rgba.exr") + "' '" + dir.path() + "' '" + want[top] + "'",
                                &out, &err),
            0)
      << out << err;
  std::printf("[ crypto ] Blender: %s covers %d pixels in charmix's decoding\n", want[top].c_str(), pixels[top]);
  EXPECT_NE(out.find("matte of " + want[top] + " covers " + std::to_string(pixels[top]) + " pixels"),
            std::string::npos)
      << out;
  for (const char* bad : {"unknown channel token", "can't process"})
    EXPECT_EQ((out + err).find(bad), std::string::npos) << bad << "\n" << out << err;
}

TEST(RenderStage, RejectsABonesFileThatIsNoRig) {
  TempDir dir;
  testing::writeText(dir.file("x.json"), "{\"format\": \"charmix.pose/1\"}");
  expectRejected(render("'" + kFox + "' -o '" + dir.file("f.exr") + "' --bones '" + dir.file("x.json") + "'"), 2,
                 "x.json", "format", dir);
}

// A rig with fewer bones than the mesh has labels is another character's: refused.
TEST(RenderStage, RejectsABonesFileOfAnotherCharacter) {
  TempDir dir;
  segmentFox(dir);
  if (::testing::Test::HasFatalFailure()) return;
  PlyMesh big = readPly(dir.file("fox/rest.ply"));
  for (int& l : big.labels) l = 1000;
  writePly(dir.file("big.ply"), big, "test");
  expectRejected(render("'" + dir.file("big.ply") + "' -o '" + dir.file("f.exr") + "' --bones '" +
                        dir.file("fox/rig.json") + "'"),
                 2, "rig.json", "part label 1000", dir);
}

}  // namespace
}  // namespace charmix

namespace charmix {
namespace {

// The plain copy is an output like the frame: a user's file in its place is kept unless
// --force, and nothing is written then.
TEST(RenderStage, KeepsAUsersFileWhereThePlainCopyGoes) {
  TempDir dir;
  testing::writeText(dir.file("f.rgba.exr"), "my own notes");
  Outcome o = render("'" + kFox + "' -o '" + dir.file("f.exr") + "' --width 32 --height 18 --spp 1");
  EXPECT_EQ(o.code, 4) << o.err;
  EXPECT_NE(o.err.find("f.rgba.exr: exists and was not written by charmix"), std::string::npos) << o.err;
  EXPECT_EQ(testing::readText(dir.file("f.rgba.exr")), "my own notes");
  EXPECT_FALSE(fs::exists(dir.file("f.exr")));
  o = render("'" + kFox + "' -o '" + dir.file("f.exr") + "' --width 32 --height 18 --spp 1 --force");
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(readExr(dir.file("f.exr")).width, 32);
  EXPECT_NE(testing::readText(dir.file("f.rgba.exr")), "my own notes");
}

}  // namespace
}  // namespace charmix
