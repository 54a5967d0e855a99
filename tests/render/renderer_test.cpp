// The integrator: coverage, depth, normals and colours checked against geometry known in
// closed form, and images independent of threads and tiles for one seed.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/palette.h"
#include "render/renderer.h"
#include "test_meshes.h"

namespace charmix {
namespace {

using testing::labelledStrips;
using testing::uvSphere;

Camera frontCamera(double distance, double fov = 30) {
  Camera c;
  c.position = {0, 0, distance};
  c.lookAt = {0, 0, 0};
  c.fovY = fov;
  return c;
}

RenderOptions smallOptions(int spp) {
  RenderOptions o;
  o.width = 96;
  o.height = 64;
  o.samplesPerPixel = spp;
  return o;
}

// Brute-force ray-triangle test (Moller-Trumbore), independent of Embree.
bool bruteForceHits(const RenderMesh& m, Vec3 o, Vec3 d, double* margin) {
  bool hit = false;
  *margin = 1;
  for (const auto& t : m.triangles) {
    auto at = [&](int i) {
      const auto& p = m.positions[t[i]];
      return Vec3{p[0], p[1], p[2]};
    };
    Vec3 e1 = at(1) - at(0), e2 = at(2) - at(0), p = cross(d, e2);
    double det = dot(e1, p);
    if (std::fabs(det) < 1e-14) continue;
    Vec3 s = o - at(0);
    double u = dot(s, p) / det;
    Vec3 q = cross(s, e1);
    double v = dot(d, q) / det, tt = dot(e2, q) / det;
    double edge = std::min({u, v, 1 - u - v});
    if (tt > 0) *margin = std::min(*margin, std::fabs(edge));  // distance to any edge
    if (tt > 0 && edge >= 0) hit = true;
  }
  return hit;
}

// Renders at one centred sample per pixel and checks alpha against an independent ray cast.
void expectAlphaIsTheRayCastSilhouette(const RenderMesh& mesh, const Camera& cam) {
  RenderOptions o = smallOptions(1);
  o.jitter = false;  // the single sample sits at the pixel centre
  RenderedImage img = renderImage(mesh, cam, Lighting{}, o);
  int ambiguous = 0, covered = 0;
  for (int y = 0; y < o.height; ++y)
    for (int x = 0; x < o.width; ++x) {
      double margin;
      Vec3 d = rayDirection(cam, o.width, o.height, x + 0.5, y + 0.5);
      bool hit = bruteForceHits(mesh, cam.position, d, &margin);
      float a = img.rgba[(y * o.width + x) * 4 + 3];
      covered += hit;
      if (margin < 1e-5) {  // grazes a triangle edge: either answer is right
        ++ambiguous;
        continue;
      }
      EXPECT_EQ(a, hit ? 1.f : 0.f) << "pixel " << x << "," << y;
    }
  EXPECT_GT(covered, o.width * o.height / 20);
  EXPECT_LT(ambiguous, o.width * o.height / 100);
}

TEST(Renderer, AlphaIsExactlyTheRayCastSilhouetteOfASphere) {
  // Coarse, so the outline is faceted and not a disc.
  expectAlphaIsTheRayCastSilhouette(uvSphere({0.1, -0.05, 0}, 0.8, 12, 24), frontCamera(4));
}

TEST(Renderer, AlphaIsExactlyTheRayCastSilhouetteOfTheFox) {
  RenderMesh fox = loadRenderMesh(std::string(CHARMIX_GOLDEN_DIR) + "/fox_parts/input.ply");
  expectAlphaIsTheRayCastSilhouette(fox, frameMesh(fox, 96, 64, 30, 35, 12, 1.05));
}

TEST(Renderer, OtherChannelsAreDefinedExactlyWhereAlphaIsNonZero) {
  RenderMesh strips = labelledStrips(0.7, 0, 3);
  RenderedImage img = renderImage(strips, frontCamera(3), Lighting{}, smallOptions(16));
  int partial = 0;
  for (int i = 0; i < img.width * img.height; ++i) {
    float a = img.rgba[i * 4 + 3];
    bool covered = a > 0;
    EXPECT_EQ(covered, std::isfinite(img.depth[i])) << i;
    EXPECT_EQ(covered, img.partId[i] >= 0) << i;
    if (!covered) {
      for (int c = 0; c < 3; ++c) EXPECT_EQ(img.rgba[i * 4 + c], 0.f);  // premultiplied
    }
    if (a > 0 && a < 1) ++partial;
  }
  EXPECT_GT(partial, 0);  // the square's edges are antialiased
}

TEST(Renderer, CoverageOfASphereMatchesItsProjectedDisc) {
  const double r = 0.6, dist = 4, fov = 30;
  RenderMesh sphere = uvSphere({0, 0, 0}, r, 96, 192);
  // A sphere seen from distance d subtends a cone of half-angle asin(r/d); its image is
  // the disc of radius tan(asin(r/d)) in the tan-plane.
  const double pi = 3.14159265358979323846;
  for (int spp : {64, 3, 8}) {  // non-square counts must not leave part of the pixel unsampled
    RenderOptions o = smallOptions(spp);
    o.width = 80;
    o.height = 80;
    RenderedImage img = renderImage(sphere, frontCamera(dist, fov), Lighting{}, o);
    double area = 0;
    for (int i = 0; i < o.width * o.height; ++i) area += img.rgba[i * 4 + 3];
    double discTan = std::tan(std::asin(r / dist));
    double pixelsPerTan = o.height / (2 * std::tan(fov * pi / 360));
    double expected = pi * std::pow(discTan * pixelsPerTan, 2);
    EXPECT_NEAR(area / expected, 1.0, spp == 64 ? 0.01 : 0.02) << spp << " spp";
  }
}

TEST(Renderer, DepthAndNormalAtTheCentreMatchTheSphere) {
  RenderMesh sphere = uvSphere({0, 0, 0}, 1, 96, 192);
  RenderOptions o = smallOptions(4);
  o.width = o.height = 33;  // odd: one pixel sits on the axis
  RenderedImage img = renderImage(sphere, frontCamera(5), Lighting{}, o);
  int c = 16 * 33 + 16;
  EXPECT_NEAR(img.depth[c], 4.0, 2e-3);
  EXPECT_NEAR(img.normal[c * 3 + 2], 1.0, 1e-3);  // facing the camera on +Z
}

TEST(Renderer, SameSeedSameImageForAnyThreadCountOrTileSize) {
  RenderMesh sphere = uvSphere({0, 0, 0}, 0.7);
  RenderOptions a = smallOptions(16);
  a.threads = 1;
  a.tileSize = 16;
  RenderOptions b = a;
  b.threads = 2;
  b.tileSize = 7;
  RenderedImage ia = renderImage(sphere, frontCamera(3), Lighting{}, a);
  RenderedImage ib = renderImage(sphere, frontCamera(3), Lighting{}, b);
  EXPECT_EQ(ia.rgba, ib.rgba);
  EXPECT_EQ(ia.shadow, ib.shadow);
  EXPECT_EQ(ia.depth, ib.depth);
  RenderOptions c = a;
  c.seed = 2;
  EXPECT_NE(renderImage(sphere, frontCamera(3), Lighting{}, c).rgba, ia.rgba);
}

TEST(Renderer, PartsMaterialShowsThePaletteColours) {
  // Grey light everywhere, no shadows on a flat facing square: each strip's colour is its
  // palette albedo times one common factor.
  Lighting l;
  l.sunIntensity = 0;
  l.skyZenith = l.skyHorizon = {1, 1, 1};
  l.ground = false;
  RenderOptions o = smallOptions(4);
  o.material = Material::Parts;
  RenderMesh strips = labelledStrips(0.7, 0, 3);
  RenderedImage img = renderImage(strips, frontCamera(3), l, o);
  auto lin = [](uint8_t v) {
    double x = v / 255.0;
    return x <= 0.04045 ? x / 12.92 : std::pow((x + 0.055) / 1.055, 2.4);
  };
  for (int part = 0; part < 3; ++part) {
    // Centre of strip `part` on the middle row.
    double worldX = -0.7 + 1.4 * (part + 0.5) / 3;
    double tanX = worldX / 3, tanHalf = std::tan(15 * 3.14159265358979323846 / 180);
    int x = int((tanX / (tanHalf * o.width / o.height) + 1) / 2 * o.width);
    int i = (o.height / 2) * o.width + x;
    ASSERT_EQ(img.partId[i], part);
    auto want = partColor(part);
    double scale = img.rgba[i * 4 + 1] / lin(want[1]);
    EXPECT_NEAR(img.rgba[i * 4 + 0], lin(want[0]) * scale, 1e-3);
    EXPECT_NEAR(img.rgba[i * 4 + 2], lin(want[2]) * scale, 1e-3);
  }
}

TEST(Renderer, AlbedoMaterialShadesWithTheVertexColoursAndFillsTheAlbedoPass) {
  // Uniform white sky, no sun, no ground: a facing flat square lit by the whole open
  // hemisphere reflects its albedo times one factor common to every pixel. The left half
  // of the square is red, the right half blue (per-vertex colours, a strip each); with no
  // colours the same mesh renders clay.
  Lighting l;
  l.sunIntensity = 0;
  l.skyZenith = l.skyHorizon = {1, 1, 1};
  l.ground = false;
  RenderOptions o = smallOptions(4);
  o.material = Material::Albedo;
  RenderMesh strips = labelledStrips(0.7, 0, 2);
  const std::array<float, 3> red{0.8f, 0.1f, 0.05f}, blue{0.05f, 0.2f, 0.9f};
  for (int v = 0; v < 8; ++v) strips.colors.push_back(v < 4 ? red : blue);
  RenderedImage img = renderImage(strips, frontCamera(3), l, o);
  const int row = (o.height / 2) * o.width;
  const int left = row + o.width / 2 - 6, right = row + o.width / 2 + 6;
  ASSERT_EQ(img.partId[left], 0);
  ASSERT_EQ(img.partId[right], 1);
  for (int c = 0; c < 3; ++c) {
    // The pass is the albedo itself (alpha 1 inside the square).
    EXPECT_NEAR(img.albedo[left * 3 + c], red[c], 1e-6);
    EXPECT_NEAR(img.albedo[right * 3 + c], blue[c], 1e-6);
  }
  const double scale = img.rgba[left * 4] / red[0];
  EXPECT_GT(scale, 0.1);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(img.rgba[left * 4 + c], red[c] * scale, 2e-3);
    EXPECT_NEAR(img.rgba[right * 4 + c], blue[c] * scale, 2e-3);
  }
  strips.colors.clear();
  RenderedImage clay = renderImage(strips, frontCamera(3), l, o);
  EXPECT_NEAR(clay.albedo[left * 3 + 0], 0.5, 1e-6);
  EXPECT_NEAR(clay.albedo[left * 3 + 2], 0.4, 1e-6);
}

TEST(Renderer, GroundCatchesTheShadowBelowAndStaysLitFarAway) {
  RenderMesh sphere = uvSphere({0, 1.0, 0}, 0.5);
  // Add a tiny speck at y = 0 so the ground plane (at the lowest vertex) sits there.
  RenderMesh scene = sphere;
  int base = int(scene.positions.size());
  scene.positions.push_back({3, 0, 3});
  scene.positions.push_back({3.001f, 0, 3});
  scene.positions.push_back({3, 0, 3.001f});
  scene.triangles.push_back({base, base + 2, base + 1});
  computeNormals(scene);
  Lighting l;
  l.sunDirection = normalize(Vec3{1, 1, 0});  // 45 degrees: the shadow falls at x = -1
  Camera cam;
  cam.position = {0, 3, 0.01};
  cam.lookAt = {0, 0, 0};
  cam.fovY = 90;
  RenderOptions o = smallOptions(16);
  o.width = o.height = 64;
  RenderedImage img = renderImage(scene, cam, l, o);
  // Looking straight down, the umbra shows left of the sphere on the middle row.
  auto shadowAt = [&](int x, int y) { return img.shadow[y * o.width + x]; };
  float nearSphere = 0;
  for (int x = 0; x < o.width; ++x)
    if (img.rgba[(32 * o.width + x) * 4 + 3] == 0) nearSphere = std::max(nearSphere, shadowAt(x, 32));
  EXPECT_GT(nearSphere, 0.6f);
  EXPECT_LT(shadowAt(1, 1), 0.05f);
  EXPECT_FLOAT_EQ(img.rgba[3], 0.f);  // the ground never adds coverage
}

}  // namespace
}  // namespace charmix

namespace charmix {
namespace {

// A square facing the camera at distance 3 and reaching 0.7 off the axis: its
// camera-space depth is 3 in every pixel; the distance along the ray to its corners
// would be sqrt(9 + 0.98) = 3.159.
TEST(Renderer, DepthIsCameraSpaceNotRayDistance) {
  RenderMesh strips = labelledStrips(0.7, 0, 3);
  RenderedImage img = renderImage(strips, frontCamera(3), Lighting{}, smallOptions(4));
  int covered = 0;
  for (size_t i = 0; i < img.depth.size(); ++i) {
    if (!std::isfinite(img.depth[i])) continue;
    ++covered;
    EXPECT_NEAR(img.depth[i], 3.0, 1e-4) << i;
  }
  EXPECT_GT(covered, 500);
}

// Cryptomatte's ranking: per pixel the parts' coverages add up to alpha (every hit is
// labelled), sorted largest first; inside a strip rank 0 is that strip alone.
TEST(Renderer, PartCoverageRanksEachPartsShareOfTheSamples) {
  RenderMesh strips = labelledStrips(0.7, 0, 3);
  RenderOptions o = smallOptions(16);
  RenderedImage img = renderImage(strips, frontCamera(3), Lighting{}, o);
  const size_t n = size_t(o.width) * o.height;
  ASSERT_EQ(img.partCoverage.size(), n * 2 * kPartRanks);
  int shared = 0;
  for (size_t i = 0; i < n; ++i) {
    const float* r = &img.partCoverage[i * 2 * kPartRanks];
    double sum = 0;
    for (int k = 0; k < kPartRanks; ++k) {
      sum += r[2 * k + 1];
      if (r[2 * k] < 0) {
        EXPECT_EQ(r[2 * k + 1], 0.f);
      }
      if (k > 0) {
        EXPECT_LE(r[2 * k + 1], r[2 * k - 1]) << i;
      }
    }
    EXPECT_NEAR(sum, img.rgba[i * 4 + 3], 1e-6) << i;
    if (r[2] >= 0) ++shared;
    if (img.rgba[i * 4 + 3] == 1 && r[2] < 0) {
      EXPECT_EQ(r[0], img.partId[i]) << i;
    }
  }
  EXPECT_GT(shared, 0);  // pixels on the seams between strips hold two parts
}

}  // namespace
}  // namespace charmix
