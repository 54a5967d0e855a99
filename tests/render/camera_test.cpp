// Cameras: rays, the EXR matrices and automatic framing agree with each other.
#include <gtest/gtest.h>

#include <cmath>

#include "render/camera.h"
#include "render/render_stage.h"

namespace charmix {
namespace {

Vec3 project(const Mat4& m, Vec3 p) {
  double x = m.m[0][0] * p.x + m.m[1][0] * p.y + m.m[2][0] * p.z + m.m[3][0];
  double y = m.m[0][1] * p.x + m.m[1][1] * p.y + m.m[2][1] * p.z + m.m[3][1];
  double w = m.m[0][3] * p.x + m.m[1][3] * p.y + m.m[2][3] * p.z + m.m[3][3];
  return {x / w, y / w, w};
}

Camera sampleCamera() {
  Camera c;
  c.position = {1.5, 2, 4};
  c.lookAt = {0.2, 0.8, -0.3};
  c.fovY = 40;
  return c;
}

TEST(Camera, LookAtProjectsToTheImageCentre) {
  Camera c = sampleCamera();
  Vec3 ndc = project(worldToNdc(c, 320, 180), c.lookAt);
  EXPECT_NEAR(ndc.x, 0.5, 1e-12);
  EXPECT_NEAR(ndc.y, 0.5, 1e-12);
  EXPECT_NEAR(ndc.z, length(c.lookAt - c.position), 1e-9);  // w is the view depth
}

TEST(Camera, RayThroughAPixelProjectsBackToIt) {
  Camera c = sampleCamera();
  const int w = 320, h = 180;
  Mat4 ndcM = worldToNdc(c, w, h);
  for (double px : {0.0, 17.5, 160.0, 320.0})
    for (double py : {0.0, 90.0, 133.25, 180.0}) {
      Vec3 p = c.position + rayDirection(c, w, h, px, py) * 3.7;
      Vec3 ndc = project(ndcM, p);
      EXPECT_NEAR(ndc.x * w, px, 1e-9);
      EXPECT_NEAR(ndc.y * h, py, 1e-9);  // NDC y points down, like pixel rows
    }
}

TEST(Camera, WorldToCameraIsLeftHandedXRightYUpZForward) {
  Camera c = sampleCamera();
  Mat4 m = worldToCamera(c);
  Vec3 ahead = transformPoint(m, c.position + normalize(c.lookAt - c.position) * 2);
  EXPECT_NEAR(ahead.x, 0, 1e-12);
  EXPECT_NEAR(ahead.y, 0, 1e-12);
  EXPECT_NEAR(ahead.z, 2, 1e-12);
  ViewFrame f = viewFrame(c);
  EXPECT_GT(f.up.y, 0);  // the world's up stays up in the image
  EXPECT_NEAR(transformPoint(m, c.position + f.right).x, 1, 1e-12);
  EXPECT_NEAR(transformPoint(m, c.position + f.up).y, 1, 1e-12);
}

TEST(Camera, FramingFitsEveryBoxCornerAndTouchesAnEdge) {
  Bounds b{{-30, 0, -12}, {35, 79, 20}};  // fox-sized, centimetres
  for (double az : {0.0, 35.0, 90.0, 200.0}) {
    Camera c = frameBounds(b, 160, 90, 30, az, 12, 1.0);
    Mat4 m = worldToNdc(c, 160, 90);
    double slack = 1;
    for (int i = 0; i < 8; ++i) {
      Vec3 q{(i & 1) ? b.hi.x : b.lo.x, (i & 2) ? b.hi.y : b.lo.y, (i & 4) ? b.hi.z : b.lo.z};
      Vec3 ndc = project(m, q);
      EXPECT_GE(ndc.x, -1e-9);
      EXPECT_LE(ndc.x, 1 + 1e-9);
      EXPECT_GE(ndc.y, -1e-9);
      EXPECT_LE(ndc.y, 1 + 1e-9);
      slack = std::min({slack, ndc.x, 1 - ndc.x, ndc.y, 1 - ndc.y});
    }
    EXPECT_LT(slack, 1e-6) << "azimuth " << az << ": framing is not tight";
  }
}

TEST(Camera, TurntableKeepsItsDistanceAndClosesTheLoop) {
  Bounds b{{-1, 0, -1}, {1, 2, 1}};
  Camera first = turntableCamera(b, 160, 90, 30, 0, 24, 35, 12, 1.1);
  Camera quarter = turntableCamera(b, 160, 90, 30, 6, 24, 35, 12, 1.1);
  Camera full = turntableCamera(b, 160, 90, 30, 24, 24, 35, 12, 1.1);
  EXPECT_NEAR(length(first.position - b.centre()), length(quarter.position - b.centre()), 1e-9);
  EXPECT_NEAR(length(first.position - full.position), 0, 1e-9);
  Vec3 a = first.position - b.centre(), q = quarter.position - b.centre();
  EXPECT_NEAR(a.x * q.x + a.z * q.z, 0, 1e-9);  // a quarter turn about +Y
  EXPECT_NEAR(a.y, q.y, 1e-9);
}

TEST(FramePattern, ReplacesTheLastRunOfHashes) {
  EXPECT_EQ(expandFramePattern("out/beauty.####.exr", 12), "out/beauty.0012.exr");
  EXPECT_EQ(expandFramePattern("f#.exr", 123), "f123.exr");
  EXPECT_EQ(expandFramePattern("plain.exr", 5), "plain.exr");
}

}  // namespace
}  // namespace charmix
