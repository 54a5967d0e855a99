// Base colour: texture sampling on an analytic checker, sRGB decoding, and the glTF
// reader's colour path (factor x texture x COLOR_0, wrap and filter modes, embedded and
// external images, unreadable images and unsupported extensions).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>

#include "core/base_colour.h"
#include "core/texture.h"
#include "io/character_reader.h"
#include "io/file_bytes.h"
#include "io/image_file.h"
#include "testkit/temp_dir.h"

namespace charmix {
namespace {

using testing::TempDir;

void expectColour(Vec3 got, Vec3 want, double tol = 1e-6) {
  EXPECT_NEAR(got.x, want.x, tol);
  EXPECT_NEAR(got.y, want.y, tol);
  EXPECT_NEAR(got.z, want.z, tol);
}

/// 4 x 2 texels, each with its own grey value k / 8 (k = i + 4 j), linear.
Texture ramp(TextureWrap s, TextureWrap t, bool nearest) {
  Texture tex;
  tex.width = 4;
  tex.height = 2;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 4; ++i)
      for (int c = 0; c < 3; ++c) tex.texels.push_back(float((i + 4 * j) / 8.0));
  tex.wrapS = s;
  tex.wrapT = t;
  tex.nearest = nearest;
  return tex;
}

double grey(int i, int j) { return (i + 4 * j) / 8.0; }

TEST(Texture, SrgbTransferFunction) {
  EXPECT_DOUBLE_EQ(srgbToLinear(0), 0);
  EXPECT_DOUBLE_EQ(srgbToLinear(1), 1);
  EXPECT_NEAR(srgbToLinear(0.5), 0.214041, 1e-6);  // IEC 61966-2-1
  EXPECT_NEAR(srgbToLinear(0.04), 0.04 / 12.92, 1e-12);  // the linear toe
  for (int v = 0; v < 256; ++v) {
    const std::array<uint8_t, 3> c{uint8_t(v), uint8_t(255 - v), uint8_t(v / 2)};
    EXPECT_EQ(linearToSrgb8(srgb8ToLinear(c)), c);
  }
}

TEST(Texture, NearestPicksTheTexelUnderTheCoordinate) {
  const Texture t = ramp(TextureWrap::Repeat, TextureWrap::Repeat, true);
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 4; ++i) {
      // Anywhere inside texel (i, j), corners excluded.
      expectColour(sampleTexture(t, (i + 0.1) / 4, (j + 0.9) / 2), Vec3{1, 1, 1} * grey(i, j));
      expectColour(sampleTexture(t, (i + 0.5) / 4, (j + 0.5) / 2), Vec3{1, 1, 1} * grey(i, j));
    }
}

TEST(Texture, LinearInterpolatesBetweenTexelCentres) {
  const Texture t = ramp(TextureWrap::ClampToEdge, TextureWrap::ClampToEdge, false);
  // At a centre: the texel itself.
  expectColour(sampleTexture(t, 1.5 / 4, 0.5 / 2), Vec3{1, 1, 1} * grey(1, 0));
  // A quarter of the way from centre (1,0) to (2,0), and halfway down to row 1.
  const double want = 0.5 * (0.75 * grey(1, 0) + 0.25 * grey(2, 0)) + 0.5 * (0.75 * grey(1, 1) + 0.25 * grey(2, 1));
  expectColour(sampleTexture(t, 1.75 / 4, 1.0 / 2), Vec3{1, 1, 1} * want);
}

TEST(Texture, WrapModesOutsideTheUnitSquare) {
  // REPEAT: u + 1 is u; u = 1.3 lies in texel 1.
  const Texture r = ramp(TextureWrap::Repeat, TextureWrap::Repeat, true);
  expectColour(sampleTexture(r, 1.3, 0.25), Vec3{1, 1, 1} * grey(1, 0));
  expectColour(sampleTexture(r, -0.2, 0.25), Vec3{1, 1, 1} * grey(3, 0));  // -0.2 + 1 = 0.8
  expectColour(sampleTexture(r, 0.1, 1.75), Vec3{1, 1, 1} * grey(0, 1));
  // MIRRORED_REPEAT: [1, 2) runs backwards; 1.3 mirrors to 0.7 (texel 2), -0.2 to 0.2.
  const Texture m = ramp(TextureWrap::MirroredRepeat, TextureWrap::MirroredRepeat, true);
  expectColour(sampleTexture(m, 1.3, 0.25), Vec3{1, 1, 1} * grey(2, 0));
  expectColour(sampleTexture(m, -0.2, 0.25), Vec3{1, 1, 1} * grey(0, 0));
  expectColour(sampleTexture(m, 2.3, 0.25), Vec3{1, 1, 1} * grey(1, 0));  // period 2
  expectColour(sampleTexture(m, 0.1, 1.25), Vec3{1, 1, 1} * grey(0, 1));  // 1.25 -> 0.75
  // CLAMP_TO_EDGE: the edge texel beyond the square.
  const Texture c = ramp(TextureWrap::ClampToEdge, TextureWrap::ClampToEdge, true);
  expectColour(sampleTexture(c, 1.3, 0.25), Vec3{1, 1, 1} * grey(3, 0));
  expectColour(sampleTexture(c, -5, 7), Vec3{1, 1, 1} * grey(0, 1));
  // Linear filtering wraps its neighbour too: at u = 0 (half a texel left of the first
  // centre) REPEAT blends the first and last texels, CLAMP keeps the first.
  const Texture rl = ramp(TextureWrap::Repeat, TextureWrap::ClampToEdge, false);
  const Texture cl = ramp(TextureWrap::ClampToEdge, TextureWrap::ClampToEdge, false);
  const Texture ml = ramp(TextureWrap::MirroredRepeat, TextureWrap::ClampToEdge, false);
  expectColour(sampleTexture(rl, 0, 0.25), Vec3{1, 1, 1} * (0.5 * grey(3, 0) + 0.5 * grey(0, 0)));
  expectColour(sampleTexture(cl, 0, 0.25), Vec3{1, 1, 1} * grey(0, 0));
  expectColour(sampleTexture(ml, 0, 0.25), Vec3{1, 1, 1} * grey(0, 0));
  // Far-off and non-finite coordinates stay in range.
  const Vec3 far = sampleTexture(r, 1e300, -1e300);
  EXPECT_TRUE(std::isfinite(far.x));
  EXPECT_TRUE(std::isfinite(sampleTexture(r, NAN, 0.5).x));
}

std::string base64(const std::string& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const uint32_t v = uint8_t(in[i]) << 16 | uint8_t(in[i + 1]) << 8 | uint8_t(in[i + 2]);
    for (int s = 18; s >= 0; s -= 6) out += k[v >> s & 63];
  }
  if (i + 1 == in.size()) {
    const uint32_t v = uint8_t(in[i]) << 16;
    out += k[v >> 18 & 63];
    out += k[v >> 12 & 63];
    out += "==";
  } else if (i + 2 == in.size()) {
    const uint32_t v = uint8_t(in[i]) << 16 | uint8_t(in[i + 1]) << 8;
    out += k[v >> 18 & 63];
    out += k[v >> 12 & 63];
    out += k[v >> 6 & 63];
    out += "=";
  }
  return out;
}

/// The checker image: 2 x 2 texels of sRGB 0, 255 / 255, 0 (first row first) in red,
/// and 128 in green and blue everywhere.
std::string checkerPng(const TempDir& dir) {
  Rgb8Image img;
  img.width = img.height = 2;
  const uint8_t r[4] = {0, 255, 255, 0};
  for (int p = 0; p < 4; ++p) img.pixels.insert(img.pixels.end(), {r[p], 128, 128});
  writeImage8(dir.file("checker.png"), img);
  return dir.file("checker.png");
}

struct BoxOptions {
  /// bufferView | data | file:<uri> | garbage | webp-only | past-buffer (a view longer
  /// than its buffer)
  std::string image = "bufferView";
  int wrapS = 10497, wrapT = 10497;
  int magFilter = 9728;  // NEAREST
  std::vector<double> factor{1, 1, 1, 1};
  bool vertexColours = false;  // COLOR_0 as normalised unsigned short VEC4
  bool unlit = false;
  nlohmann::json transform;  // KHR_texture_transform of the base colour texture, if set
};

/// A one-joint character: a unit box's 12 triangles with one vertex per corner per
/// triangle, whose texture coordinates are `uvs` (cycled).
std::string writeTexturedBox(const TempDir& dir, const BoxOptions& o, const std::vector<std::array<float, 2>>& uvs) {
  std::vector<float> pos;
  const int faces[6][4][3] = {{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {{0, 0, 1}, {0, 1, 1}, {1, 1, 1}, {1, 0, 1}},
                              {{0, 0, 0}, {0, 1, 0}, {0, 1, 1}, {0, 0, 1}}, {{1, 0, 0}, {1, 0, 1}, {1, 1, 1}, {1, 1, 0}},
                              {{0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 0}}, {{0, 1, 0}, {1, 1, 0}, {1, 1, 1}, {0, 1, 1}}};
  for (const auto& f : faces)
    for (int c : {0, 1, 2, 0, 2, 3})
      for (int a = 0; a < 3; ++a) pos.push_back(float(f[c][a]));
  const size_t nv = pos.size() / 3;
  std::string buf(reinterpret_cast<const char*>(pos.data()), pos.size() * 4);
  auto align = [&] { while (buf.size() % 4) buf += '\0'; };
  const size_t uvOff = buf.size();
  for (size_t v = 0; v < nv; ++v) buf.append(reinterpret_cast<const char*>(uvs[v % uvs.size()].data()), 8);
  const size_t jOff = buf.size();
  for (size_t v = 0; v < nv; ++v) buf.append(std::string("\0\0\0\0", 4));
  const size_t wOff = buf.size();
  for (size_t v = 0; v < nv; ++v) {
    const float w[4] = {1, 0, 0, 0};
    buf.append(reinterpret_cast<const char*>(w), 16);
  }
  const size_t cOff = buf.size();
  for (size_t v = 0; v < nv; ++v) {
    // Half green in every vertex (sRGB-free: COLOR_0 is linear).
    const uint16_t c[4] = {65535, 32768, 65535, 65535};
    buf.append(reinterpret_cast<const char*>(c), 8);
  }
  align();
  const size_t imgOff = buf.size();
  std::string png = testing::readText(checkerPng(dir));
  if (o.image == "garbage") png = "this is not a PNG at all";
  if (o.image == "bufferView" || o.image == "garbage" || o.image == "past-buffer") buf += png;
  align();
  nlohmann::json j;
  j["asset"] = {{"version", "2.0"}};
  j["scene"] = 0;
  j["scenes"] = {{{"nodes", {0, 1}}}};
  j["nodes"] = {{{"name", "root"}}, {{"name", "box"}, {"mesh", 0}, {"skin", 0}}};
  j["skins"] = {{{"joints", {0}}}};
  nlohmann::json attrs = {{"POSITION", 0}, {"TEXCOORD_0", 1}, {"JOINTS_0", 2}, {"WEIGHTS_0", 3}};
  if (o.vertexColours) attrs["COLOR_0"] = 4;
  j["meshes"] = {{{"primitives", {{{"attributes", attrs}, {"material", 0}}}}}};
  j["accessors"] = {
      {{"bufferView", 0}, {"componentType", 5126}, {"count", nv}, {"type", "VEC3"}, {"min", {0, 0, 0}}, {"max", {1, 1, 1}}},
      {{"bufferView", 1}, {"componentType", 5126}, {"count", nv}, {"type", "VEC2"}},
      {{"bufferView", 2}, {"componentType", 5121}, {"count", nv}, {"type", "VEC4"}},
      {{"bufferView", 3}, {"componentType", 5126}, {"count", nv}, {"type", "VEC4"}},
      {{"bufferView", 4}, {"componentType", 5123}, {"normalized", true}, {"count", nv}, {"type", "VEC4"}}};
  j["bufferViews"] = {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", nv * 12}},
                      {{"buffer", 0}, {"byteOffset", uvOff}, {"byteLength", nv * 8}},
                      {{"buffer", 0}, {"byteOffset", jOff}, {"byteLength", nv * 4}},
                      {{"buffer", 0}, {"byteOffset", wOff}, {"byteLength", nv * 16}},
                      {{"buffer", 0}, {"byteOffset", cOff}, {"byteLength", nv * 8}},
                      {{"buffer", 0}, {"byteOffset", imgOff},
                       {"byteLength", std::max<size_t>(png.size(), 1) * (o.image == "past-buffer" ? 64 : 1)}}};
  j["buffers"] = {{{"byteLength", buf.size()},
                   {"uri", "data:application/octet-stream;base64," + base64(buf)}}};
  nlohmann::json mat = {{"name", "checker"},
                        {"pbrMetallicRoughness", {{"baseColorFactor", o.factor}, {"baseColorTexture", {{"index", 0}}}}}};
  if (!o.transform.is_null()) {
    mat["pbrMetallicRoughness"]["baseColorTexture"]["extensions"] = {{"KHR_texture_transform", o.transform}};
    j["extensionsUsed"] = {"KHR_texture_transform"};
  }
  if (o.unlit) {
    mat["extensions"] = {{"KHR_materials_unlit", nlohmann::json::object()}};
    j["extensionsUsed"] = {"KHR_materials_unlit"};
  }
  j["materials"] = {mat};
  j["samplers"] = {{{"wrapS", o.wrapS}, {"wrapT", o.wrapT}, {"magFilter", o.magFilter}}};
  if (o.image == "webp-only") {
    j["textures"] = {{{"sampler", 0}, {"extensions", {{"EXT_texture_webp", {{"source", 0}}}}}}};
    j["extensionsUsed"] = {"EXT_texture_webp"};
  } else {
    j["textures"] = {{{"sampler", 0}, {"source", 0}}};
  }
  if (o.image == "bufferView" || o.image == "garbage" || o.image == "webp-only" ||
      o.image == "past-buffer")
    j["images"] = {{{"name", "checker"}, {"bufferView", 5}, {"mimeType", "image/png"}}};
  else if (o.image == "data")
    j["images"] = {{{"name", "checker"}, {"uri", "data:image/png;base64," + base64(png)}}};
  else
    j["images"] = {{{"uri", o.image.substr(5)}}};
  const std::string path = dir.file("box.gltf");
  testing::writeText(path, j.dump());
  return path;
}

// The checker's red channel at texel (i, j), linear: sRGB 0 or 1 decode to themselves.
double checkerRed(int i, int j) { return (i + j) % 2 == 0 ? 0.0 : 1.0; }
const double kGrey128 = 0.2158605;  // sRGB 128 / 255 decoded

TEST(BaseColour, GltfCheckerTextureEachWrapModeAndFilter) {
  // Every vertex reads the texture at one of these coordinates: inside, and outside
  // [0, 1] on both axes.
  const std::vector<std::array<float, 2>> uvs{{0.25f, 0.25f}, {0.75f, 0.25f}, {1.25f, 0.25f}, {-0.25f, 0.75f}, {0.25f, 1.75f}, {0.75f, -0.25f}};
  struct Case {
    int wrap;
    // Texel (i, j) each uv lands in.
    std::vector<std::array<int, 2>> texel;
  };
  const Case cases[] = {
      {10497, {{0, 0}, {1, 0}, {0, 0}, {1, 1}, {0, 1}, {1, 1}}},  // REPEAT
      {33648, {{0, 0}, {1, 0}, {1, 0}, {0, 1}, {0, 0}, {1, 0}}},  // MIRRORED_REPEAT
      {33071, {{0, 0}, {1, 0}, {1, 0}, {0, 1}, {0, 1}, {1, 0}}},  // CLAMP_TO_EDGE
  };
  for (const Case& c : cases) {
    TempDir dir;
    BoxOptions o;
    o.wrapS = o.wrapT = c.wrap;
    o.factor = {0.5, 1, 1, 1};
    Character ch = loadCharacter(writeTexturedBox(dir, o, uvs), true);
    EXPECT_TRUE(ch.warnings.empty()) << (ch.warnings.empty() ? "" : ch.warnings[0]);
    ASSERT_EQ(ch.textures.size(), 1u);
    EXPECT_TRUE(ch.textures[0].nearest);
    ASSERT_EQ(ch.mesh.baseColours.size(), 36u);
    for (size_t v = 0; v < 36; ++v) {
      const auto& t = c.texel[v % uvs.size()];
      SCOPED_TRACE("wrap " + std::to_string(c.wrap) + " vertex " + std::to_string(v));
      expectColour(ch.mesh.baseColours[v], {0.5 * checkerRed(t[0], t[1]), kGrey128, kGrey128}, 1e-5);
    }
  }
}

TEST(BaseColour, LinearFilterAndBarycentricTextureCoordinates) {
  // LINEAR: at the image's centre (0.5, 0.5) the four texels blend equally: red 0.5.
  TempDir dir;
  BoxOptions o;
  o.magFilter = 9729;
  o.wrapS = o.wrapT = 33071;
  Character ch = loadCharacter(writeTexturedBox(dir, o, {{0.5f, 0.5f}, {0.25f, 0.25f}, {0.75f, 0.25f}}), true);
  ASSERT_FALSE(ch.textures.empty());
  EXPECT_FALSE(ch.textures[0].nearest);
  expectColour(ch.mesh.baseColours[0], {0.5, kGrey128, kGrey128}, 1e-5);
  expectColour(ch.mesh.baseColours[1], {0, kGrey128, kGrey128}, 1e-5);  // a texel centre
  // Inside the triangle: the texture at the interpolated coordinate, not the mean of the
  // corners' colours. Weights (0, 0.5, 0.5) give uv (0.5, 0.25): red 0.5 (halfway between
  // centres 0 and 1 of row 0); the corners' colours would average (0 + 1) / 2 too, so take
  // (0.2, 0.4, 0.4): uv (0.5, 0.3) is still red 0.5, the corners' mean 0.5 * 0.2 + 0.4.
  const Vec3 inside = surfaceBaseColour(ch, ch.mesh.triangles[0], {0.2, 0.4, 0.4});
  EXPECT_NEAR(inside.x, 0.5, 1e-5);
}

TEST(BaseColour, VertexColoursFactorAndUnlit) {
  TempDir dir;
  BoxOptions o;
  o.vertexColours = true;
  o.unlit = true;
  o.factor = {1, 0.5, 1, 1};
  Character ch = loadCharacter(writeTexturedBox(dir, o, {{0.75f, 0.25f}}), true);
  ASSERT_EQ(ch.materials.size(), 1u);
  EXPECT_TRUE(ch.materials[0].unlit);
  // red 1 (texel (1, 0)) x 1 x 1; green 128 x 0.5 x 32768/65535; blue 128 x 1 x 1.
  expectColour(ch.mesh.baseColours[0], {1, kGrey128 * 0.5 * 32768 / 65535.0, kGrey128}, 1e-5);
}

TEST(BaseColour, TextureTransformMovesTheCoordinates) {
  // uv' = T R S uv (KHR_texture_transform). An offset of half the image moves (0.25, 0.25)
  // from texel (0, 0) (red 0) to (1, 0) (red 1); a quarter turn takes (0.25, 0.75) to
  // (0.75, -0.25), texel (1, 1) under REPEAT (red 0), where it was in texel (0, 1) (red 1).
  struct Case {
    nlohmann::json transform;
    std::array<float, 2> uv;
    double red;
  };
  const Case cases[] = {{nlohmann::json(), {0.25f, 0.25f}, 0},
                        {{{"offset", {0.5, 0}}}, {0.25f, 0.25f}, 1},
                        {nlohmann::json(), {0.25f, 0.75f}, 1},
                        {{{"rotation", M_PI / 2}}, {0.25f, 0.75f}, 0},
                        {{{"scale", {3, 1}}}, {0.25f, 0.25f}, 1}};  // u 0.75: texel (1, 0)
  for (const Case& c : cases) {
    TempDir dir;
    BoxOptions o;
    o.transform = c.transform;
    Character ch = loadCharacter(writeTexturedBox(dir, o, {c.uv}), true);
    EXPECT_TRUE(ch.warnings.empty());
    EXPECT_NEAR(ch.mesh.baseColours[0].x, c.red, 1e-6) << c.transform.dump();
  }
}

TEST(BaseColour, EmbeddedAsDataUriOrExternalFile) {
  for (std::string image : {"data", "file:checker.png"}) {
    TempDir dir;
    BoxOptions o;
    o.image = image;
    Character ch = loadCharacter(writeTexturedBox(dir, o, {{0.75f, 0.25f}}), true);
    EXPECT_TRUE(ch.warnings.empty()) << image;
    expectColour(ch.mesh.baseColours[0], {1, kGrey128, kGrey128}, 1e-5);
  }
}

TEST(BaseColour, UnreadableImageLeavesTheFactorColourAndOneWarning) {
  for (std::string image :
       {"file:missing.png", "garbage", "webp-only", "file:empty.png", "file:huge.png", "past-buffer"}) {
    TempDir dir;
    testing::writeText(dir.file("empty.png"), "");
    // A PNG header claiming 100000 x 100000 texels (and nothing after it): refused before
    // any decoder allocates for it.
    testing::writeText(dir.file("huge.png"), std::string("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR\0\x01\x86\xa0\0\x01\x86\xa0\x08\x02\0\0\0", 29));
    BoxOptions o;
    o.image = image;
    o.factor = {0.25, 0.5, 1, 1};
    Character ch = loadCharacter(writeTexturedBox(dir, o, {{0.75f, 0.25f}}), true);
    ASSERT_EQ(ch.warnings.size(), 1u) << image;
    const std::string& w = ch.warnings[0];
    EXPECT_EQ(w.find('\n'), std::string::npos) << w;
    EXPECT_NE(w.find(image == "webp-only" ? "EXT_texture_webp" : "images[0]"), std::string::npos) << w;
    if (image.rfind("file:", 0) == 0) EXPECT_NE(w.find(image.substr(5)), std::string::npos) << w;
    if (image == "file:huge.png") EXPECT_NE(w.find("100000 x 100000"), std::string::npos) << w;
    EXPECT_TRUE(ch.textures.empty());
    for (const Vec3& c : ch.mesh.baseColours) expectColour(c, {0.25, 0.5, 1});
    // Without colours the same file reads as before, silently.
    Character plain = loadCharacter(dir.file("box.gltf"));
    EXPECT_TRUE(plain.warnings.empty());
    EXPECT_TRUE(plain.mesh.baseColours.empty());
  }
}

}  // namespace
}  // namespace charmix
