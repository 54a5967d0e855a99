// The sky dome: the gradient's ends, and lat-long environment lookups by direction.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>
#include <cmath>
#include <vector>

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

}  // namespace
}  // namespace charmix
