// The EXR frame format: channels, pixel types, compression and header metadata survive a
// round trip and open in the standard tools.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>
#include <cmath>
#include <filesystem>
#include <limits>

#include "core/errors.h"
#include "io/exr_file.h"
#include "testkit/temp_dir.h"

namespace charmix {
namespace {

using testing::TempDir;

ExrFrame sampleFrame() {
  ExrFrame f;
  f.width = 5;
  f.height = 3;
  size_t n = 15;
  for (size_t i = 0; i < n; ++i) {
    bool covered = i % 3 != 0;
    float a = covered ? 0.5f + 0.125f * (i % 4) : 0.f;  // exact in half
    f.rgba.insert(f.rgba.end(), {0.25f * a, 0.5f * a, 0.125f * a, a});
    f.depth.push_back(covered ? 10.f + 0.001f * i : std::numeric_limits<float>::infinity());
    f.normal.insert(f.normal.end(), {0.f, covered ? 1.f : 0.f, 0.f});
    f.partId.push_back(covered ? float(i) : -1.f);
    f.shadow.push_back(0.25f);
  }
  f.worldToCamera.m[3] = {1, 2, 3, 1};
  f.worldToNdc.m[0][1] = 0.5;
  f.frame = 12;
  f.t = 0.375;
  f.source = "fox";
  f.target = "cesium_man";
  f.version = "0.1.0";
  return f;
}

TEST(ExrFile, RoundTripsChannelsAndMetadata) {
  TempDir dir;
  ExrFrame f = sampleFrame();
  writeExr(dir.file("f.exr"), f);
  ExrFrame g = readExr(dir.file("f.exr"));
  ASSERT_EQ(g.width, 5);
  ASSERT_EQ(g.height, 3);
  EXPECT_EQ(g.rgba, f.rgba);      // these values are exact in half precision
  EXPECT_EQ(g.depth, f.depth);    // Z is 32-bit float
  EXPECT_EQ(g.partId, f.partId);  // integers are exact in 32-bit float
  EXPECT_EQ(g.normal, f.normal);
  EXPECT_EQ(g.frame, 12);
  EXPECT_DOUBLE_EQ(g.t, 0.375);
  EXPECT_EQ(g.source, "fox");
  EXPECT_EQ(g.target, "cesium_man");
  EXPECT_EQ(g.version, "0.1.0");
  EXPECT_EQ(g.worldToCamera.translation().z, 3);
  EXPECT_EQ(g.worldToNdc.m[0][1], 0.5);
}

TEST(ExrFile, UsesHalfColourFloatDepthAndZip) {
  TempDir dir;
  writeExr(dir.file("f.exr"), sampleFrame());
  auto in = OIIO::ImageInput::open(dir.file("f.exr"));
  ASSERT_TRUE(in);
  const OIIO::ImageSpec& spec = in->spec();
  EXPECT_EQ(spec.get_string_attribute("compression"), "zip");
  for (int c = 0; c < spec.nchannels; ++c) {
    const std::string& name = spec.channelnames[c];
    OIIO::TypeDesc t = spec.channelformat(c);
    if (name == "Z" || name == "partid") EXPECT_EQ(t, OIIO::TypeDesc::FLOAT) << name;
    else EXPECT_EQ(t, OIIO::TypeDesc::HALF) << name;
  }
  EXPECT_EQ(spec.nchannels, int(exrChannelNames().size()));
}

TEST(ExrFile, ExrheaderAndOiiotoolListTheChannels) {
  TempDir dir;
  writeExr(dir.file("f.exr"), sampleFrame());
  std::string out;
  if (testing::runCommand("exrheader '" + dir.file("f.exr") + "'", &out, nullptr) != 0)
    GTEST_SKIP() << "exrheader not installed";
  for (const char* needle : {"R, 16-bit floating-point", "A, 16-bit", "Z, 32-bit floating-point",
                             "N.x, 16-bit", "N.y", "N.z", "partid, 32-bit", "zip",
                             "worldToCamera (type m44f)", "worldToNDC (type m44f)",
                             "charmix:frame (type int): 12"})
    EXPECT_NE(out.find(needle), std::string::npos) << needle << "\n" << out;
  ASSERT_EQ(testing::runCommand("oiiotool --info -v '" + dir.file("f.exr") + "'", &out, nullptr), 0);
  for (const char* needle : {"R (half)", "A (half)", "Z (float)", "partid (float)", "N.x (half)",
                             "N.y (half)", "N.z (half)", "compression: \"zip\""})
    EXPECT_NE(out.find(needle), std::string::npos) << needle << "\n" << out;
}

TEST(ExrFile, FailedWriteLeavesNothingBehind) {
  TempDir dir;
  EXPECT_THROW(writeExr(dir.file("missing/f.exr"), sampleFrame()), IoError);
  ExrFrame bad = sampleFrame();
  bad.depth.pop_back();
  EXPECT_THROW(writeExr(dir.file("f.exr"), bad), IoError);
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

}  // namespace
}  // namespace charmix
