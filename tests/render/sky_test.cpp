// The sky dome: the gradient's ends, and lat-long environment lookups by direction.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>
#include <cmath>
#include <fstream>
#include <vector>

#include "core/errors.h"
#include "render/sky.h"
#include "testkit/temp_dir.h"

namespace charmix {
namespace {

TEST(Sky, GradientRunsFromHorizonToZenith) {
  Lighting l;
  l.skyIntensity = 2;
  Sky sky(l);
  Vec3 up = sky.radiance({0, 1, 0}), side = sky.radiance({1, 0, 0});
  EXPECT_NEAR(up.z, l.skyZenith.z * 2, 1e-12);
  EXPECT_NEAR(side.x, l.skyHorizon.x * 2, 1e-12);
}

TEST(Sky, EnvironmentIsLookedUpLatLongWithYUp) {
  // 8 x 4 lat-long: top two rows red (sky), bottom two blue (ground); column 2 (u = 0.25..
  // 0.375, phi = 90..135 degrees from -Z towards +X) is green in the top rows.
  testing::TempDir dir;
  const int w = 8, h = 4;
  std::vector<float> px(w * h * 3, 0.f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float* p = &px[(y * w + x) * 3];
      if (y >= 2) p[2] = 1;
      else if (x == 2) p[1] = 1;
      else p[0] = 1;
    }
  std::string path = dir.file("env.exr");
  auto out = OIIO::ImageOutput::create(path);
  ASSERT_TRUE(out && out->open(path, OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::FLOAT)));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, px.data()) && out->close());
  Lighting l;
  l.environment = path;
  Sky sky(l);
  Vec3 up = sky.radiance(normalize(Vec3{0.1, 1, 0.1}));
  EXPECT_EQ(up.x, 1);
  EXPECT_EQ(sky.radiance(normalize(Vec3{0, -1, 0.1})).z, 1);
  // phi = atan2(x, -z) = 112.5 degrees: between +X (90) and +Z (180), slightly up.
  Vec3 d = normalize(Vec3{std::sin(1.9635), 0.3, -std::cos(1.9635)});
  EXPECT_EQ(sky.radiance(d).y, 1);
}

/// A Radiance file of `w` x 2 pixels: row 0 RGBE (128, 64, 32, 129) = (1.0, 0.5, 0.25)
/// up to the +0.5 rounding of the decoder, row 1 black; `rle` encodes each row as runs.
std::string radianceFile(int w, bool rle) {
  std::string s = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X " + std::to_string(w) + "\n";
  const unsigned char rows[2][4] = {{128, 64, 32, 129}, {0, 0, 0, 0}};
  for (const auto& px : rows) {
    if (rle) {
      s += {char(2), char(2), char(w >> 8), char(w & 255)};
      for (int c = 0; c < 4; ++c) s += {char(128 + w), char(px[c])};  // one run per channel
    } else {
      for (int x = 0; x < w; ++x) s.append(reinterpret_cast<const char*>(px), 4);
    }
  }
  return s;
}

TEST(Sky, RadianceEnvironmentsReadFlatAndRunLengthEncoded) {
  for (bool rle : {false, true}) {
    testing::TempDir dir;
    const std::string path = dir.file("env.hdr");
    {
      std::ofstream(path, std::ios::binary) << radianceFile(8, rle);
    }
    Lighting l;
    l.environment = path;
    Sky sky(l);
    Vec3 up = sky.radiance(normalize(Vec3{0.1, 1, 0.1}));  // row 0
    EXPECT_NEAR(up.x, 128.5 / 128, 1e-6) << (rle ? "rle" : "flat");
    EXPECT_NEAR(up.y, 64.5 / 128, 1e-6);
    EXPECT_NEAR(up.z, 32.5 / 128, 1e-6);
    EXPECT_EQ(sky.radiance(normalize(Vec3{0, -1, 0.1})).x, 0);  // row 1, e = 0: black
  }
}

TEST(Sky, BrokenOrUnknownEnvironmentsNameTheFile) {
  testing::TempDir dir;
  auto message = [&](const std::string& name, const std::string& bytes) {
    const std::string path = dir.file(name);
    std::ofstream(path, std::ios::binary) << bytes;
    Lighting l;
    l.environment = path;
    try {
      Sky sky(l);
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string full = radianceFile(8, true);
  EXPECT_NE(message("cut.hdr", full.substr(0, full.size() - 3)).find("truncated"), std::string::npos);
  EXPECT_NE(message("plain.hdr", "P3 2 2 255\n").find("Radiance"), std::string::npos);
  EXPECT_NE(message("env.png", "\x89PNG").find("unsupported image type"), std::string::npos);
  EXPECT_NE(message("bad.exr", "not an exr").find("EXR"), std::string::npos);
}

}  // namespace
}  // namespace charmix
