#include "io/exr_file.h"

#include <unistd.h>

#include <OpenImageIO/imageio.h>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "core/errors.h"
#include "io/file_bytes.h"

namespace charmix {
namespace {

constexpr int kChannels = 10;

// Imath stores matrices row-major for row vectors (p' = p * M), which is exactly the
// column-major storage of our column-vector Mat4: copy the 16 numbers in order.
void toImath(const Mat4& m, float out[16]) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) out[c * 4 + r] = static_cast<float>(m.m[c][r]);
}

Mat4 fromImath(const float in[16]) {
  Mat4 m;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) m.m[c][r] = in[c * 4 + r];
  return m;
}

}  // namespace

const std::vector<std::string>& exrChannelNames() {
  static const std::vector<std::string> names = {"R",   "G",   "B",   "A",      "Z",
                                                 "N.x", "N.y", "N.z", "partid", "shadow"};
  return names;
}

void writeExr(const std::string& path, const ExrFrame& f) {
  const size_t n = size_t(f.width) * size_t(f.height);
  if (f.width <= 0 || f.height <= 0 || f.rgba.size() != n * 4 || f.depth.size() != n ||
      f.normal.size() != n * 3 || f.partId.size() != n || f.shadow.size() != n)
    throw IoError(path, "internal: frame buffers do not match the image size");

  AtomicFile tmp(path);  // same folder, same extension
  auto out = OIIO::ImageOutput::create("exr");
  if (!out) throw IoError(path, "OpenImageIO has no EXR writer");

  OIIO::ImageSpec spec(f.width, f.height, kChannels, OIIO::TypeDesc::HALF);
  spec.channelnames = exrChannelNames();
  spec.channelformats = {OIIO::TypeDesc::HALF,  OIIO::TypeDesc::HALF,  OIIO::TypeDesc::HALF,
                         OIIO::TypeDesc::HALF,  OIIO::TypeDesc::FLOAT, OIIO::TypeDesc::HALF,
                         OIIO::TypeDesc::HALF,  OIIO::TypeDesc::HALF,  OIIO::TypeDesc::FLOAT,
                         OIIO::TypeDesc::HALF};
  spec.alpha_channel = 3;
  spec.z_channel = 4;
  spec.attribute("compression", "zip");
  spec.attribute("oiio:ColorSpace", "Linear");
  spec.attribute("Software", std::string("charmix ") + f.version);
  float m[16];
  toImath(f.worldToCamera, m);
  spec.attribute("worldToCamera", OIIO::TypeMatrix44, m);
  toImath(f.worldToNdc, m);
  spec.attribute("worldToNDC", OIIO::TypeMatrix44, m);
  spec.attribute("charmix:frame", f.frame);
  spec.attribute("charmix:t", static_cast<float>(f.t));
  spec.attribute("charmix:source", f.source);
  spec.attribute("charmix:target", f.target);
  spec.attribute("charmix:version", f.version);

  std::vector<float> pixels(n * kChannels);
  for (size_t i = 0; i < n; ++i) {
    float* px = &pixels[i * kChannels];
    for (int c = 0; c < 4; ++c) px[c] = f.rgba[i * 4 + c];
    px[4] = f.depth[i];
    for (int c = 0; c < 3; ++c) px[5 + c] = f.normal[i * 3 + c];
    px[8] = f.partId[i];
    px[9] = f.shadow[i];
  }
  if (!out->open(tmp.tempPath(), spec) ||
      !out->write_image(OIIO::TypeDesc::FLOAT, pixels.data()) || !out->close()) {
    std::string err = out->geterror();
    throw IoError(path, "EXR write failed: " + (err.empty() ? std::string("unknown error") : err));
  }
  tmp.commit();
}

ExrFrame readExr(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw InputError(path, "", "cannot open as an image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  ExrFrame f;
  f.width = spec.width;
  f.height = spec.height;
  const size_t n = size_t(f.width) * size_t(f.height);
  std::vector<float> all(n * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, all.data()))
    throw InputError(path, "", "cannot read pixels: " + in->geterror());
  auto channel = [&](const std::string& name) {
    for (int c = 0; c < spec.nchannels; ++c)
      if (spec.channelnames[c] == name) return c;
    throw InputError(path, "channel " + name, "missing");
  };
  auto copy = [&](std::vector<float>& dst, std::initializer_list<const char*> names) {
    std::vector<int> idx;
    for (const char* nm : names) idx.push_back(channel(nm));
    dst.resize(n * idx.size());
    for (size_t i = 0; i < n; ++i)
      for (size_t k = 0; k < idx.size(); ++k)
        dst[i * idx.size() + k] = all[i * spec.nchannels + idx[k]];
  };
  copy(f.rgba, {"R", "G", "B", "A"});
  copy(f.depth, {"Z"});
  copy(f.normal, {"N.x", "N.y", "N.z"});
  copy(f.partId, {"partid"});
  copy(f.shadow, {"shadow"});
  auto matrix = [&](const char* name, Mat4& dst) {
    const OIIO::ParamValue* pv = spec.find_attribute(name, OIIO::TypeMatrix44, false);
    if (!pv) throw InputError(path, std::string("header.") + name, "missing");
    dst = fromImath(static_cast<const float*>(pv->data()));
  };
  matrix("worldToCamera", f.worldToCamera);
  matrix("worldToNDC", f.worldToNdc);
  f.frame = spec.get_int_attribute("charmix:frame", 0);
  f.t = spec.get_float_attribute("charmix:t", 0.f);
  f.source = spec.get_string_attribute("charmix:source");
  f.target = spec.get_string_attribute("charmix:target");
  f.version = spec.get_string_attribute("charmix:version");
  return f;
}

}  // namespace charmix
