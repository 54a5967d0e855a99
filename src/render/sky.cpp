#include "render/sky.h"

#include <ImfArray.h>
#include <ImfRgbaFile.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "core/errors.h"
#include "io/file_bytes.h"

namespace charmix {
namespace {

struct RgbImage {
  int width = 0, height = 0;
  std::vector<float> rgb;  // rows top to bottom
};

RgbImage readExrRgb(const std::string& path) {
  RgbImage img;
  { const InputFile check(path); }  // a regular file within the input cap, before OpenEXR opens it
  try {
    Imf::RgbaInputFile in(path.c_str());  // any of RGB(A), Y(A), luminance-chroma
    const Imath::Box2i dw = in.dataWindow();
    img.width = dw.max.x - dw.min.x + 1;
    img.height = dw.max.y - dw.min.y + 1;
    Imf::Array2D<Imf::Rgba> px(img.height, img.width);
    in.setFrameBuffer(&px[0][0] - dw.min.x - dw.min.y * img.width, 1, img.width);
    in.readPixels(dw.min.y, dw.max.y);
    img.rgb.resize(size_t(img.width) * img.height * 3);
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        const Imf::Rgba& p = px[y][x];
        float* o = &img.rgb[(size_t(y) * img.width + x) * 3];
        o[0] = p.r, o[1] = p.g, o[2] = p.b;
      }
  } catch (const std::exception& e) {
    throw InputError(path, "environment", std::string("cannot read as EXR: ") + e.what());
  }
  return img;
}

/// Radiance RGBE (.hdr, .pic): a text header ending in a blank line, the resolution line
/// `-Y H +X W` (rows top to bottom), then scanlines either flat (4 bytes a pixel) or
/// run-length encoded per channel (a line starting 2 2 followed by the width).
RgbImage readRadiance(const std::string& path) {
  const std::vector<unsigned char> bytes = readFileBytes(path);
  auto fail = [&](const std::string& why) { return InputError(path, "environment", why); };
  size_t pos = 0;
  auto line = [&] {
    std::string l;
    while (pos < bytes.size() && bytes[pos] != '\n') l += char(bytes[pos++]);
    if (pos >= bytes.size()) throw fail("truncated header");
    ++pos;
    return l;
  };
  if (line().rfind("#?", 0) != 0) throw fail("not a Radiance HDR file (no #? signature)");
  for (std::string l = line(); !l.empty(); l = line())
    if (l.rfind("FORMAT=", 0) == 0 && l != "FORMAT=32-bit_rle_rgbe")
      throw fail("unsupported " + l + " (expected 32-bit_rle_rgbe)");
  RgbImage img;
  {
    const std::string res = line();
    char ys[3] = {0}, xs[3] = {0};
    if (std::sscanf(res.c_str(), "%2s %d %2s %d", ys, &img.height, xs, &img.width) != 4 ||
        std::strcmp(ys, "-Y") != 0 || std::strcmp(xs, "+X") != 0)
      throw fail("resolution line '" + res + "': only -Y H +X W is supported");
    if (img.width < 1 || img.height < 1 || img.width > 65536 || img.height > 65536)
      throw fail("resolution " + res + " is out of range");
  }
  img.rgb.resize(size_t(img.width) * img.height * 3);
  std::vector<unsigned char> scan(size_t(img.width) * 4);
  auto byte = [&] {
    if (pos >= bytes.size()) throw fail("truncated pixel data");
    return bytes[pos++];
  };
  for (int y = 0; y < img.height; ++y) {
    const bool rle = img.width >= 8 && img.width < 32768 && pos + 4 <= bytes.size() &&
                     bytes[pos] == 2 && bytes[pos + 1] == 2 && !(bytes[pos + 2] & 0x80);
    if (rle) {
      if (((bytes[pos + 2] << 8) | bytes[pos + 3]) != img.width) throw fail("scanline width mismatch");
      pos += 4;
      for (int c = 0; c < 4; ++c)
        for (int x = 0; x < img.width;) {
          int count = byte();
          if (count > 128) {  // a run of one value
            count -= 128;
            if (x + count > img.width) throw fail("run past the end of a scanline");
            const unsigned char v = byte();
            for (int k = 0; k < count; ++k) scan[size_t(x++) * 4 + c] = v;
          } else {  // literal values
            if (count == 0 || x + count > img.width) throw fail("bad literal run in a scanline");
            for (int k = 0; k < count; ++k) scan[size_t(x++) * 4 + c] = byte();
          }
        }
    } else {
      for (size_t k = 0; k < scan.size(); ++k) scan[k] = byte();
    }
    for (int x = 0; x < img.width; ++x) {
      const unsigned char* p = &scan[size_t(x) * 4];
      const float scale = p[3] ? std::ldexp(1.f, int(p[3]) - 136) : 0.f;  // 2^(e-128) / 256
      float* o = &img.rgb[(size_t(y) * img.width + x) * 3];
      for (int c = 0; c < 3; ++c) o[c] = (p[c] + 0.5f) * scale;
    }
  }
  return img;
}

}  // namespace

Sky::Sky(const Lighting& lighting) : light_(lighting) {
  if (light_.environment.empty()) return;
  std::string ext = std::filesystem::path(light_.environment).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  RgbImage img;
  if (ext == ".exr") img = readExrRgb(light_.environment);
  else if (ext == ".hdr" || ext == ".pic") img = readRadiance(light_.environment);
  else
    throw InputError(light_.environment, "environment",
                     "unsupported image type '" + ext + "' (lat-long .exr or .hdr)");
  if (img.width < 2 || img.height < 1)
    throw InputError(light_.environment, "environment", "expected an RGB lat-long image");
  envWidth_ = img.width;
  envHeight_ = img.height;
  env_ = std::move(img.rgb);
}

Vec3 Sky::radiance(Vec3 d) const {
  if (env_.empty()) {
    // Smooth gradient, brightest at the horizon; below it the same horizon colour so a
    // scene without ground still gets fill light from underneath.
    double h = std::clamp(d.y, 0.0, 1.0);
    double w = std::sqrt(h);
    return (light_.skyHorizon * (1 - w) + light_.skyZenith * w) * light_.skyIntensity;
  }
  constexpr double kPi = 3.14159265358979323846;
  double phi = std::atan2(d.x, -d.z) + light_.environmentRotation * kPi / 180;
  double u = phi / (2 * kPi);
  u -= std::floor(u);
  double v = std::acos(std::clamp(d.y, -1.0, 1.0)) / kPi;
  int x = std::min(envWidth_ - 1, int(u * envWidth_));
  int y = std::min(envHeight_ - 1, int(v * envHeight_));
  const float* p = &env_[(size_t(y) * envWidth_ + x) * 3];
  return Vec3{p[0], p[1], p[2]} * light_.skyIntensity;
}

}  // namespace charmix
