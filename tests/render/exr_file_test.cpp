// The EXR frame format: channels, pixel types, compression, header metadata and the
// Cryptomatte of the parts survive a round trip and open cleanly in the standard tools
// (exrheader, oiiotool, ffmpeg, Blender; each test skips only when its tool is absent).
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "io/cryptomatte.h"
#include "io/exr_file.h"
#include "testkit/temp_dir.h"

namespace charmix {
namespace {

using testing::TempDir;

bool have(const char* tool) {
  std::string out, err;
  return testing::runCommand(std::string("command -v ") + tool, &out, &err) == 0;
}

// A w x h frame: the left third uncovered, the middle "Hips" (part 0) alone, the right
// third shared 3:1 between "Spine" (part 1) and "Hips".
ExrFrame sampleFrame(int w = 6, int h = 3) {
  ExrFrame f;
  f.width = w;
  f.height = h;
  const size_t n = size_t(w) * h;
  f.partCoverage.assign(n * 2 * kPartRanks, 0.f);
  for (size_t i = 0; i < n; ++i) {
    const int x = int(i % w), zone = 3 * x / w;
    const bool covered = zone > 0;
    float a = covered ? 0.5f + 0.125f * (i % 5) : 0.f;  // exact in half
    if (x == 0 || zone == 1) a = covered ? 1.f : 0.f;
    f.rgba.insert(f.rgba.end(), {0.25f * a, 0.5f * a, 0.125f * a, a});
    f.depth.push_back(covered ? 10.f + 0.001f * i : std::numeric_limits<float>::infinity());
    f.normal.insert(f.normal.end(), {0.f, covered ? 1.f : 0.f, 0.f});
    f.partId.push_back(zone == 0 ? -1.f : zone == 1 ? 0.f : 1.f);
    f.shadow.push_back(0.25f);
    float* r = &f.partCoverage[i * 2 * kPartRanks];
    for (int k = 0; k < kPartRanks; ++k) r[2 * k] = -1;
    if (zone == 1) r[0] = 0, r[1] = a;
    if (zone == 2) r[0] = 1, r[1] = 0.75f * a, r[2] = 0, r[3] = 0.25f * a;
  }
  f.partNames = {"Hips", "Spine"};
  f.worldToCamera.m[3] = {1, 2, 3, 1};
  f.worldToNdc.m[0][1] = 0.5;
  f.frame = 12;
  f.t = 0.375;
  f.source = "fox";
  f.target = "cesium_man";
  f.version = "0.1.0";
  return f;
}

TEST(ExrFile, RoundTripsChannelsCryptomatteAndMetadata) {
  TempDir dir;
  ExrFrame f = sampleFrame();
  writeExr(dir.file("f.exr"), f);
  ExrFrame g = readExr(dir.file("f.exr"));
  ASSERT_EQ(g.width, 6);
  ASSERT_EQ(g.height, 3);
  EXPECT_EQ(g.rgba, f.rgba);      // these values are exact in half precision
  EXPECT_EQ(g.depth, f.depth);    // depth is 32-bit float
  EXPECT_EQ(g.partId, f.partId);  // integers are exact in 32-bit float
  EXPECT_EQ(g.normal, f.normal);
  EXPECT_EQ(g.shadow, f.shadow);
  EXPECT_EQ(g.partCoverage, f.partCoverage);  // ids back to indices through the names
  EXPECT_EQ(g.partNames, f.partNames);
  EXPECT_EQ(g.frame, 12);
  EXPECT_DOUBLE_EQ(g.t, 0.375);
  EXPECT_EQ(g.source, "fox");
  EXPECT_EQ(g.target, "cesium_man");
  EXPECT_EQ(g.version, "0.1.0");
  EXPECT_EQ(g.worldToCamera.translation().z, 3);
  EXPECT_EQ(g.worldToNdc.m[0][1], 0.5);
}

TEST(ExrFile, UnnamedPartsGetIndexNames) {
  TempDir dir;
  ExrFrame f = sampleFrame();
  f.partNames = {"Hips"};
  writeExr(dir.file("f.exr"), f);
  EXPECT_EQ(readExr(dir.file("f.exr")).partNames, (std::vector<std::string>{"Hips", "part1"}));
}

// Part by part: the beauty alone in part 0, then one part per pass.
TEST(ExrFile, PartsChannelsTypesAndCompression) {
  TempDir dir;
  writeExr(dir.file("f.exr"), sampleFrame());
  auto in = OIIO::ImageInput::open(dir.file("f.exr"));
  ASSERT_TRUE(in);
  std::vector<std::string> parts, channels;
  for (int s = 0; in->seek_subimage(s, 0); ++s) {
    const OIIO::ImageSpec& spec = in->spec();
    parts.push_back(spec.get_string_attribute("oiio:subimagename"));
    EXPECT_EQ(spec.get_string_attribute("compression"), "zip");
    for (int c = 0; c < spec.nchannels; ++c) {
      const std::string& name = spec.channelnames[c];
      channels.push_back(name);
      const bool exact = name == "depth.Z" || name == "partid.X" || name.rfind("CryptoBone", 0) == 0;
      EXPECT_EQ(spec.channelformat(c), exact ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::HALF) << name;
    }
  }
  EXPECT_EQ(parts, (std::vector<std::string>{"rgba", "depth", "normal", "shadow", "partid", "CryptoBone", "albedo"}));
  EXPECT_EQ(channels, exrChannelNames());
  EXPECT_EQ(channels.size(), 4u + 1 + 3 + 1 + 1 + 2 * kPartRanks + 3);

  auto rgba = OIIO::ImageInput::open(exrRgbaPath(dir.file("f.exr")));
  ASSERT_TRUE(rgba);
  EXPECT_EQ(rgba->spec().channelnames, (std::vector<std::string>{"R", "G", "B", "A"}));
  EXPECT_FALSE(rgba->seek_subimage(1, 0));
  EXPECT_EQ(exrRgbaPath("a/beauty.0007.exr"), "a/beauty.0007.rgba.exr");
}

// The manifest in the header decodes every id in the CryptoBone channels to a part name.
TEST(ExrFile, CryptomatteManifestDecodesTheIds) {
  TempDir dir;
  writeExr(dir.file("f.exr"), sampleFrame());
  auto in = OIIO::ImageInput::open(dir.file("f.exr"));
  ASSERT_TRUE(in);
  ASSERT_TRUE(in->seek_subimage(5, 0));
  const OIIO::ImageSpec& spec = in->spec();
  const std::string key = "cryptomatte/" + cryptomatteKey("CryptoBone") + "/";
  EXPECT_EQ(spec.get_string_attribute(key + "name"), "CryptoBone");
  EXPECT_EQ(spec.get_string_attribute(key + "hash"), "MurmurHash3_32");
  EXPECT_EQ(spec.get_string_attribute(key + "conversion"), "uint32_to_float32");
  nlohmann::json manifest = nlohmann::json::parse(spec.get_string_attribute(key + "manifest"));
  EXPECT_EQ(manifest.size(), 2u);
  std::map<uint32_t, std::string> byBits;
  for (auto& [name, hex] : manifest.items()) byBits[uint32_t(std::stoul(hex.get<std::string>(), nullptr, 16))] = name;
  std::vector<float> px(size_t(spec.width) * spec.height * spec.nchannels);
  ASSERT_TRUE(in->read_image(5, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, px.data()));
  std::map<std::string, double> coverage;
  for (size_t i = 0; i < px.size(); i += 2) {
    if (px[i] == 0) {
      EXPECT_EQ(px[i + 1], 0.f);
      continue;
    }
    uint32_t bits;
    std::memcpy(&bits, &px[i], 4);
    ASSERT_TRUE(byBits.count(bits)) << std::hex << bits;
    coverage[byBits[bits]] += px[i + 1];
  }
  ASSERT_EQ(coverage.size(), 2u);
  // Middle third: Hips alone at alpha 1 (2 pixels x 3 rows); right third: Hips 1/4, Spine 3/4.
  ExrFrame f = sampleFrame();
  double hips = 0, spine = 0;
  for (size_t i = 0; i < f.partCoverage.size(); i += 2) {
    if (f.partCoverage[i] == 0) hips += f.partCoverage[i + 1];
    if (f.partCoverage[i] == 1) spine += f.partCoverage[i + 1];
  }
  EXPECT_NEAR(coverage["Hips"], hips, 1e-6);
  EXPECT_NEAR(coverage["Spine"], spine, 1e-6);
}

TEST(ExrFile, ExrheaderAndOiiotoolListTheChannels) {
  TempDir dir;
  writeExr(dir.file("f.exr"), sampleFrame());
  std::string out, err;
  if (!have("exrheader")) GTEST_SKIP() << "exrheader not installed (scripts/setup installs it)";
  ASSERT_EQ(testing::runCommand("exrheader '" + dir.file("f.exr") + "'", &out, &err), 0) << err;
  for (const char* needle : {"R, 16-bit floating-point", "A, 16-bit", "depth.Z, 32-bit floating-point",
                             "normal.X, 16-bit", "normal.Y", "normal.Z", "shadow.Y, 16-bit",
                             "partid.X, 32-bit", "CryptoBone00.R, 32-bit", "CryptoBone02.A, 32-bit",
                             "zip", "worldToCamera (type m44f)", "worldToNDC (type m44f)",
                             "charmix:frame (type int): 12", "/manifest (type string)", "uint32_to_float32"})
    EXPECT_NE(out.find(needle), std::string::npos) << needle << "\n" << out;
  for (const char* stale : {"partid,", " Z,", "N.x"}) EXPECT_EQ(out.find(stale), std::string::npos) << stale;
  ASSERT_EQ(testing::runCommand("oiiotool --info -v -a '" + dir.file("f.exr") + "'", &out, &err), 0) << err;
  for (const char* needle : {"7 subimages: 6x3 [h,h,h,h], 6x3 [f], 6x3 [h,h,h], 6x3 [h], 6x3 [f], 6x3 [f,f,f,f,f,f,f,f,f,f,f,f], 6x3 [h,h,h]",
                             "channel list: R, G, B, A\n", "channel list: depth.Z\n",
                             "channel list: normal.X, normal.Y, normal.Z\n", "channel list: shadow.Y\n",
                             "channel list: partid.X\n", "channel list: CryptoBone00.R, CryptoBone00.G",
                             "CryptoBone02.B, CryptoBone02.A\n", "channel list: albedo.R, albedo.G, albedo.B\n",
                             "compression: \"zip\"", "cryptomatte/"})
    EXPECT_NE(out.find(needle), std::string::npos) << needle << "\n" << out;
  // oiiotool's statistics of the beauty: alpha is 0 in the left third, up to 1 elsewhere.
  ASSERT_EQ(testing::runCommand("oiiotool --stats '" + dir.file("f.exr") + "'", &out, &err), 0) << err;
  EXPECT_NE(out.find("Min: 0.000000 0.000000 0.000000 0.000000"), std::string::npos) << out;
  EXPECT_NE(out.find("Max: 0.250000 0.500000 0.125000 1.000000"), std::string::npos) << out;
}

// ffmpeg reads the plain copy, whatever the rig, as an ordinary RGBA image with no warning
// on stderr; it reads the multi-part file's first part too while its header is short
// (ffmpeg 5.1 loses its place in a header at an attribute of 256 bytes or more, which a
// manifest of more than a handful of bones is: docs/exr.md).
TEST(ExrFile, FfmpegDecodesWithoutWarnings) {
  if (!have("ffmpeg")) GTEST_SKIP() << "ffmpeg not installed (scripts/setup installs it)";
  TempDir dir;
  ExrFrame small = sampleFrame(64, 32), rig = small;
  for (int i = 0; i < 60; ++i) rig.partNames.push_back("mixamorig:LeftHandIndex" + std::to_string(i));
  writeExr(dir.file("small.exr"), small);
  writeExr(dir.file("rig.exr"), rig);
  for (const std::string& exr : {dir.file("small.exr"), exrRgbaPath(dir.file("small.exr")), exrRgbaPath(dir.file("rig.exr"))}) {
    std::string out, err;
    std::filesystem::remove(dir.file("out.png"));
    ASSERT_EQ(testing::runCommand("ffmpeg -nostdin -v warning -y -i '" + exr + "' -frames:v 1 -update 1 '" +
                                      dir.file("out.png") + "'",
                                  &out, &err),
              0)
        << exr << "\n" << err;
    EXPECT_EQ(err, "") << exr;
    EXPECT_GT(std::filesystem::file_size(dir.file("out.png")), 0u);
  }
}

// Blender 3.4 headless: the multi-part frame is a multi-layer image offering every pass
// to the compositor, without channel errors; its Cryptomatte node picks "Spine" by name;
// the plain copy loads with the same pixels and renders non-black as a sequencer strip.
TEST(ExrFile, BlenderReadsPassesCryptomatteAndSequencerStrip) {
  if (!have("blender")) GTEST_SKIP() << "blender not installed (scripts/setup installs it)";
  TempDir dir;
  writeExr(dir.file("f.exr"), sampleFrame(60, 30));
  const std::string script = std::string(CHARMIX_TEST_DATA) + "/../../scripts/blender-exr-check.py";
  std::string out, err;
  const int code = testing::runCommand("blender -b --factory-startup --python-exit-code 1 --python '" + script +
                                           "' -- '" + dir.file("f.exr") + "' '" + exrRgbaPath(dir.file("f.exr")) +
                                           "' '" + dir.path() + "' Spine",
                                       &out, &err);
  ASSERT_EQ(code, 0) << out << err;
  for (size_t at = out.find("check:"); at != std::string::npos; at = out.find("check:", at + 1))
    std::printf("[ blender ] %s\n", out.substr(at, out.find('\n', at) - at).c_str());
  EXPECT_NE(out.find("check: ok"), std::string::npos) << out;
  for (const char* bad : {"unknown channel token", "can't process", "Error"})
    EXPECT_EQ((out + err).find(bad), std::string::npos) << bad << "\n" << out << err;
  // The plain copy's pixels as written, premultiplied (Blender's rows run bottom to top).
  const ExrFrame f = sampleFrame(60, 30);
  for (int x : {0, 30, 50}) {
    const float* p = &f.rgba[4 * (size_t(29) * 60 + x)];
    char want[96];
    std::snprintf(want, sizeof want, "pixel %d,0 = %.4f,%.4f,%.4f,%.4f", x, p[0], p[1], p[2], p[3]);
    EXPECT_NE(out.find(want), std::string::npos) << want << "\n" << out;
  }
  // Spine covers the right third (20 x 30 pixels) and nothing else; the strip shows the
  // covered two thirds (40 x 30).
  EXPECT_NE(out.find("matte of Spine covers 600 pixels"), std::string::npos) << out;
  EXPECT_NE(out.find("sequencer strip 60x30, 1200 non-black pixels"), std::string::npos) << out;
}

TEST(ExrFile, FailedWriteLeavesNothingBehind) {
  TempDir dir;
  EXPECT_THROW(writeExr(dir.file("missing/f.exr"), sampleFrame()), IoError);
  ExrFrame bad = sampleFrame();
  bad.depth.pop_back();
  EXPECT_THROW(writeExr(dir.file("f.exr"), bad), IoError);
  bad = sampleFrame();
  bad.partCoverage.pop_back();
  EXPECT_THROW(writeExr(dir.file("f.exr"), bad), IoError);
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(ExrFile, ReadNamesAMissingPass) {
  TempDir dir;
  writeExr(dir.file("f.exr"), sampleFrame());
  // The plain copy is a frame without passes.
  try {
    readExr(exrRgbaPath(dir.file("f.exr")));
    FAIL() << "read a frame without passes";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("depth.Z"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace charmix
