#include "io/exr_file.h"

#include <unistd.h>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfFloatAttribute.h>
#include <ImfMatrixAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <ImfCompression.h>
#include <Imath/half.h>
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <limits>

#include "core/errors.h"
#include "io/file_bytes.h"

namespace charmix {
namespace {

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

/// Where each channel lives in an ExrFrame: the buffer, its floats per pixel and the
/// channel's place among them. Z and partid are stored as exact floats, the rest as half.
struct ChannelLayout {
  const char* name;
  std::vector<float> ExrFrame::*buffer;
  int stride, offset;
  bool full;
};

constexpr ChannelLayout kLayout[] = {
    {"R", &ExrFrame::rgba, 4, 0, false},     {"G", &ExrFrame::rgba, 4, 1, false},
    {"B", &ExrFrame::rgba, 4, 2, false},     {"A", &ExrFrame::rgba, 4, 3, false},
    {"Z", &ExrFrame::depth, 1, 0, true},     {"N.x", &ExrFrame::normal, 3, 0, false},
    {"N.y", &ExrFrame::normal, 3, 1, false}, {"N.z", &ExrFrame::normal, 3, 2, false},
    {"partid", &ExrFrame::partId, 1, 0, true}, {"shadow", &ExrFrame::shadow, 1, 0, false},
};

}  // namespace

const std::vector<std::string>& exrChannelNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const ChannelLayout& c : kLayout) v.push_back(c.name);
    return v;
  }();
  return names;
}

void writeExr(const std::string& path, const ExrFrame& f) {
  const size_t n = size_t(f.width) * size_t(f.height);
  if (f.width <= 0 || f.height <= 0 || f.rgba.size() != n * 4 || f.depth.size() != n ||
      f.normal.size() != n * 3 || f.partId.size() != n || f.shadow.size() != n)
    throw IoError(path, "internal: frame buffers do not match the image size");

  AtomicFile tmp(path);  // same folder, same extension
  try {
    Imf::Header header(f.width, f.height);
    header.compression() = Imf::ZIP_COMPRESSION;
    for (const ChannelLayout& c : kLayout)
      header.channels().insert(c.name, Imf::Channel(c.full ? Imf::FLOAT : Imf::HALF));
    header.insert("Software", Imf::StringAttribute("charmix " + f.version));
    Imath::M44f w2c, w2n;
    toImath(f.worldToCamera, &w2c[0][0]);
    toImath(f.worldToNdc, &w2n[0][0]);
    header.insert("worldToCamera", Imf::M44fAttribute(w2c));
    header.insert("worldToNDC", Imf::M44fAttribute(w2n));
    header.insert("charmix:frame", Imf::IntAttribute(f.frame));
    header.insert("charmix:t", Imf::FloatAttribute(static_cast<float>(f.t)));
    header.insert("charmix:source", Imf::StringAttribute(f.source));
    header.insert("charmix:target", Imf::StringAttribute(f.target));
    header.insert("charmix:version", Imf::StringAttribute(f.version));

    // Float channels are read from the frame in place; half channels from a converted
    // copy (OpenEXR converts types when reading, not when writing).
    Imf::FrameBuffer fb;
    std::vector<std::vector<Imath::half>> halves;
    halves.reserve(std::size(kLayout));
    for (const ChannelLayout& c : kLayout) {
      const std::vector<float>& v = f.*c.buffer;
      if (c.full) {
        const size_t xs = sizeof(float) * c.stride;
        fb.insert(c.name, Imf::Slice(Imf::FLOAT,
                                     const_cast<char*>(reinterpret_cast<const char*>(v.data() + c.offset)),
                                     xs, xs * size_t(f.width)));
        continue;
      }
      std::vector<Imath::half>& hv = halves.emplace_back(n);
      for (size_t i = 0; i < n; ++i) hv[i] = Imath::half(v[i * c.stride + c.offset]);
      fb.insert(c.name, Imf::Slice(Imf::HALF, reinterpret_cast<char*>(hv.data()), sizeof(Imath::half),
                                   sizeof(Imath::half) * size_t(f.width)));
    }
    Imf::OutputFile out(tmp.tempPath().c_str(), header);
    out.setFrameBuffer(fb);
    out.writePixels(f.height);
  } catch (const std::exception& e) {
    throw IoError(path, std::string("EXR write failed: ") + e.what());
  }
  tmp.commit();
}

ExrFrame readExr(const std::string& path) {
  ExrFrame f;
  { const InputFile check(path); }  // a regular file within the input cap, before OpenEXR opens it
  try {
    Imf::InputFile in(path.c_str());
    const Imf::Header& hd = in.header();
    const Imath::Box2i dw = hd.dataWindow();
    f.width = dw.max.x - dw.min.x + 1;
    f.height = dw.max.y - dw.min.y + 1;
    if (f.width <= 0 || f.height <= 0) throw InputError(path, "dataWindow", "is empty");
    const size_t n = size_t(f.width) * size_t(f.height);
    f.rgba.assign(n * 4, 0.f);
    f.depth.assign(n, 0.f);
    f.normal.assign(n * 3, 0.f);
    f.partId.assign(n, 0.f);
    f.shadow.assign(n, 0.f);
    Imf::FrameBuffer fb;
    for (const ChannelLayout& c : kLayout) {
      if (!hd.channels().findChannel(c.name)) throw InputError(path, std::string("channel ") + c.name, "missing");
      std::vector<float>& v = f.*c.buffer;
      const size_t xs = sizeof(float) * c.stride, ys = xs * size_t(f.width);
      // The buffer's origin sits at data-window pixel (0, 0).
      char* base = reinterpret_cast<char*>(v.data() + c.offset) - dw.min.x * ptrdiff_t(xs) - dw.min.y * ptrdiff_t(ys);
      fb.insert(c.name, Imf::Slice(Imf::FLOAT, base, xs, ys));
    }
    in.setFrameBuffer(fb);
    in.readPixels(dw.min.y, dw.max.y);
    auto matrix = [&](const char* name, Mat4& dst) {
      const auto* a = hd.findTypedAttribute<Imf::M44fAttribute>(name);
      if (!a) throw InputError(path, std::string("header.") + name, "missing");
      dst = fromImath(&a->value()[0][0]);
    };
    matrix("worldToCamera", f.worldToCamera);
    matrix("worldToNDC", f.worldToNdc);
    if (const auto* a = hd.findTypedAttribute<Imf::IntAttribute>("charmix:frame")) f.frame = a->value();
    if (const auto* a = hd.findTypedAttribute<Imf::FloatAttribute>("charmix:t")) f.t = a->value();
    auto text = [&](const char* name) {
      const auto* a = hd.findTypedAttribute<Imf::StringAttribute>(name);
      return a ? a->value() : std::string();
    };
    f.source = text("charmix:source");
    f.target = text("charmix:target");
    f.version = text("charmix:version");
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(path, "", std::string("cannot read as EXR: ") + e.what());
  }
  return f;
}

}  // namespace charmix
