#include "io/exr_file.h"

#include <ImfChannelList.h>
#include <ImfCompression.h>
#include <ImfFloatAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputPart.h>
#include <ImfIntAttribute.h>
#include <ImfMatrixAttribute.h>
#include <ImfMultiPartInputFile.h>
#include <ImfMultiPartOutputFile.h>
#include <ImfOutputFile.h>
#include <ImfOutputPart.h>
#include <ImfPartType.h>
#include <ImfStringAttribute.h>
#include <Imath/half.h>

#include <cstring>
#include <map>
#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "io/cryptomatte.h"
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

/// One channel: its part, its buffer in an ExrFrame, floats per pixel there and its place
/// among them, and whether it is stored as 32-bit float (depth and ids must be exact).
struct ChannelLayout {
  const char* part;
  const char* name;
  std::vector<float> ExrFrame::*buffer;
  int stride, offset;
  bool full;
  bool optional = false;  // added after frames were written without it: absent reads as 0
};

constexpr int kCoverageStride = 2 * kPartRanks;

// Part "rgba" first, with nothing but R G B A: readers of one part (ffmpeg, most viewers)
// see an ordinary RGBA image. Every other pass is a `layer.token` channel in its own part,
// one token letter each, as Blender's multi-layer reader and Nuke expect.
const std::vector<ChannelLayout>& layout() {
  static const std::vector<ChannelLayout> l = [] {
    std::vector<ChannelLayout> v = {
        {"rgba", "R", &ExrFrame::rgba, 4, 0, false},
        {"rgba", "G", &ExrFrame::rgba, 4, 1, false},
        {"rgba", "B", &ExrFrame::rgba, 4, 2, false},
        {"rgba", "A", &ExrFrame::rgba, 4, 3, false},
        {"depth", "depth.Z", &ExrFrame::depth, 1, 0, true},
        {"normal", "normal.X", &ExrFrame::normal, 3, 0, false},
        {"normal", "normal.Y", &ExrFrame::normal, 3, 1, false},
        {"normal", "normal.Z", &ExrFrame::normal, 3, 2, false},
        {"shadow", "shadow.Y", &ExrFrame::shadow, 1, 0, false},
        {"partid", "partid.X", &ExrFrame::partId, 1, 0, true},
    };
    // CryptoBone00.R G B A = id rank 0, coverage rank 0, id rank 1, coverage rank 1; 01 ...
    static std::vector<std::string> names;
    for (int layer = 0; layer < kPartRanks / 2; ++layer)
      for (const char* c : {"R", "G", "B", "A"})
        names.push_back(std::string(kPartLayer) + (layer < 10 ? "0" : "") + std::to_string(layer) + "." + c);
    for (size_t i = 0; i < names.size(); ++i)
      v.push_back({kPartLayer, names[i].c_str(), &ExrFrame::partCoverage, kCoverageStride, int(i), true});
    for (int c = 0; c < 3; ++c)
      v.push_back({"albedo", c == 0 ? "albedo.R" : c == 1 ? "albedo.G" : "albedo.B", &ExrFrame::albedo, 3, c, false, true});
    return v;
  }();
  return l;
}

std::vector<std::string> partOrder() {
  std::vector<std::string> parts;
  for (const ChannelLayout& c : layout())
    if (parts.empty() || parts.back() != c.part) parts.push_back(c.part);
  return parts;
}

// What a header carries beyond the frame's camera and identity.
enum class Crypto { None, Metadata, MetadataAndPartList };

void insertAttributes(Imf::Header& h, const ExrFrame& f, Crypto cryptomatte) {
  h.compression() = Imf::ZIP_COMPRESSION;
  h.insert("Software", Imf::StringAttribute("charmix " + f.version));
  Imath::M44f w2c, w2n;
  toImath(f.worldToCamera, &w2c[0][0]);
  toImath(f.worldToNdc, &w2n[0][0]);
  h.insert("worldToCamera", Imf::M44fAttribute(w2c));
  h.insert("worldToNDC", Imf::M44fAttribute(w2n));
  h.insert("charmix:frame", Imf::IntAttribute(f.frame));
  h.insert("charmix:t", Imf::FloatAttribute(static_cast<float>(f.t)));
  h.insert("charmix:source", Imf::StringAttribute(f.source));
  h.insert("charmix:target", Imf::StringAttribute(f.target));
  h.insert("charmix:version", Imf::StringAttribute(f.version));
  if (cryptomatte == Crypto::None) return;
  int parts = 0;
  for (size_t i = 0; i < f.partCoverage.size(); i += 2) parts = std::max(parts, int(f.partCoverage[i]) + 1);
  parts = std::max(parts, int(f.partNames.size()));
  std::vector<std::string> names;
  for (int i = 0; i < parts; ++i) names.push_back(exrPartName(f, i));
  if (cryptomatte == Crypto::MetadataAndPartList)
    h.insert("charmix:parts", Imf::StringAttribute(nlohmann::json(names).dump()));
  const std::string key = "cryptomatte/" + cryptomatteKey(kPartLayer) + "/";
  h.insert(key + "name", Imf::StringAttribute(kPartLayer));
  h.insert(key + "hash", Imf::StringAttribute("MurmurHash3_32"));
  h.insert(key + "conversion", Imf::StringAttribute("uint32_to_float32"));
  h.insert(key + "manifest", Imf::StringAttribute(cryptomatteManifest(names)));
}

// Half channels are written from a converted copy (OpenEXR converts types when reading,
// not when writing); float channels straight from the frame, ids from their hashes.
struct Slices {
  std::vector<std::vector<Imath::half>> halves;
  std::vector<std::vector<float>> floats;
};

Imf::FrameBuffer frameBufferFor(const std::string& part, const ExrFrame& f, Slices& keep) {
  const size_t n = size_t(f.width) * size_t(f.height);
  Imf::FrameBuffer fb;
  std::map<int, float> ids;  // part index -> Cryptomatte id
  for (const ChannelLayout& c : layout()) {
    if (part != c.part) continue;
    const std::vector<float>& v = f.*c.buffer;
    if (c.buffer == &ExrFrame::partCoverage) {
      std::vector<float>& out = keep.floats.emplace_back(n, 0.f);
      if (v.empty()) {  // no parts: every id 0 ("no object"), every coverage 0
        fb.insert(c.name, Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(out.data()), sizeof(float),
                                     sizeof(float) * size_t(f.width)));
        continue;
      }
      const bool isId = c.offset % 2 == 0;
      for (size_t i = 0; i < n; ++i) {
        const float x = v[i * c.stride + c.offset];
        if (!isId) {
          out[i] = x;
          continue;
        }
        const int index = int(x);
        if (index < 0) {
          out[i] = 0;  // the specification's "no object"
          continue;
        }
        auto it = ids.find(index);
        if (it == ids.end()) it = ids.emplace(index, cryptomatteId(exrPartName(f, index))).first;
        out[i] = it->second;
      }
      fb.insert(c.name, Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(out.data()), sizeof(float),
                                   sizeof(float) * size_t(f.width)));
    } else if (c.full) {
      const size_t xs = sizeof(float) * c.stride;
      fb.insert(c.name, Imf::Slice(Imf::FLOAT, const_cast<char*>(reinterpret_cast<const char*>(v.data() + c.offset)),
                                   xs, xs * size_t(f.width)));
    } else {
      std::vector<Imath::half>& hv = keep.halves.emplace_back(n);
      for (size_t i = 0; i < n; ++i) hv[i] = Imath::half(v[i * c.stride + c.offset]);
      fb.insert(c.name, Imf::Slice(Imf::HALF, reinterpret_cast<char*>(hv.data()), sizeof(Imath::half),
                                   sizeof(Imath::half) * size_t(f.width)));
    }
  }
  return fb;
}

void writeLayered(const AtomicFile& tmp, const ExrFrame& f) {
  const std::string& path = tmp.path();
  try {
    std::vector<Imf::Header> headers;
    for (const std::string& part : partOrder()) {
      Imf::Header h(f.width, f.height);
      h.setName(part);
      h.setType(Imf::SCANLINEIMAGE);
      for (const ChannelLayout& c : layout())
        if (part == c.part) h.channels().insert(c.name, Imf::Channel(c.full ? Imf::FLOAT : Imf::HALF));
      // Blender's Cryptomatte node reads the metadata of part 0 only; the part list, which
      // no other tool reads, stays out of it (ffmpeg 5.1 parses part 0's header and loses
      // its place at long attributes, see docs/exr.md).
      insertAttributes(h, f, part == "rgba" ? Crypto::Metadata : Crypto::MetadataAndPartList);
      headers.push_back(h);
    }
    Imf::MultiPartOutputFile out(tmp.tempPath().c_str(), headers.data(), int(headers.size()));
    for (size_t p = 0; p < headers.size(); ++p) {
      Slices keep;
      Imf::OutputPart part(out, int(p));
      part.setFrameBuffer(frameBufferFor(headers[p].name(), f, keep));
      part.writePixels(f.height);
    }
  } catch (const std::exception& e) {
    throw IoError(path, std::string("EXR write failed: ") + e.what());
  }
}

void writeRgba(const AtomicFile& tmp, const ExrFrame& f) {
  const std::string& path = tmp.path();
  try {
    Imf::Header h(f.width, f.height);
    for (const char* c : {"R", "G", "B", "A"}) h.channels().insert(c, Imf::Channel(Imf::HALF));
    insertAttributes(h, f, Crypto::None);
    Slices keep;
    Imf::OutputFile out(tmp.tempPath().c_str(), h);
    out.setFrameBuffer(frameBufferFor("rgba", f, keep));
    out.writePixels(f.height);
  } catch (const std::exception& e) {
    throw IoError(path, std::string("EXR write failed: ") + e.what());
  }
}

// OpenEXR writes through a buffered stream whose last flush, at close, can fail unseen (a
// full disk, a file-size limit): the written file must read back whole before it replaces
// anything.
void checkComplete(const AtomicFile& tmp) {
  bool complete = false;
  try {
    Imf::MultiPartInputFile in(tmp.tempPath().c_str());
    complete = true;
    for (int p = 0; p < in.parts(); ++p) complete = complete && in.partComplete(p);
  } catch (const std::exception&) {
    complete = false;
  }
  if (!complete) throw IoError(tmp.path(), "EXR write failed: the written file is incomplete (disk full?)");
}

}  // namespace

std::string exrPartName(const ExrFrame& f, int index) {
  if (index >= 0 && size_t(index) < f.partNames.size() && !f.partNames[index].empty())
    return f.partNames[index];
  return "part" + std::to_string(index);
}

const std::vector<std::string>& exrChannelNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const ChannelLayout& c : layout()) v.push_back(c.name);
    return v;
  }();
  return names;
}

std::string exrRgbaPath(const std::string& path) {
  const size_t dot = path.size() >= 4 ? path.size() - 4 : 0;
  return path.substr(0, dot) + ".rgba" + path.substr(dot);
}

void writeExr(const std::string& path, const ExrFrame& f) {
  const size_t n = size_t(f.width) * size_t(f.height);
  if (f.width <= 0 || f.height <= 0 || f.rgba.size() != n * 4 || f.depth.size() != n ||
      f.normal.size() != n * 3 || f.partId.size() != n || f.shadow.size() != n ||
      (!f.partCoverage.empty() && f.partCoverage.size() != n * kCoverageStride) ||
      (!f.albedo.empty() && f.albedo.size() != n * 3))
    throw IoError(path, "internal: frame buffers do not match the image size");
  if (f.albedo.empty()) {
    ExrFrame withAlbedo = f;
    withAlbedo.albedo.assign(n * 3, 0.f);
    writeExr(path, withAlbedo);
    return;
  }
  // Both files written and checked before either replaces an earlier frame.
  AtomicFile layered(path), rgba(exrRgbaPath(path));
  writeLayered(layered, f);
  writeRgba(rgba, f);
  checkComplete(layered);
  checkComplete(rgba);
  rgba.commit();
  layered.commit();
}

ExrFrame readExr(const std::string& path) {
  ExrFrame f;
  { const InputFile check(path); }  // a regular file within the input cap, before OpenEXR opens it
  try {
    Imf::MultiPartInputFile in(path.c_str());
    const Imf::Header& hd = in.header(0);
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
    f.partCoverage.assign(n * kCoverageStride, 0.f);
    f.albedo.assign(n * 3, 0.f);
    std::vector<bool> found(layout().size(), false);
    for (int p = 0; p < in.parts(); ++p) {
      const Imf::Header& ph = in.header(p);
      if (ph.dataWindow() != dw) throw InputError(path, "part " + std::to_string(p) + " dataWindow", "differs from part 0");
      Imf::FrameBuffer fb;
      for (size_t i = 0; i < layout().size(); ++i) {
        const ChannelLayout& c = layout()[i];
        if (!ph.channels().findChannel(c.name)) continue;
        found[i] = true;
        std::vector<float>& v = f.*c.buffer;
        const size_t xs = sizeof(float) * c.stride, ys = xs * size_t(f.width);
        // The buffer's origin sits at data-window pixel (0, 0).
        char* base = reinterpret_cast<char*>(v.data() + c.offset) - dw.min.x * ptrdiff_t(xs) - dw.min.y * ptrdiff_t(ys);
        fb.insert(c.name, Imf::Slice(Imf::FLOAT, base, xs, ys));
      }
      Imf::InputPart part(in, p);
      part.setFrameBuffer(fb);
      part.readPixels(dw.min.y, dw.max.y);
    }
    for (size_t i = 0; i < layout().size(); ++i)
      if (!found[i] && !layout()[i].optional)
        throw InputError(path, std::string("channel ") + layout()[i].name, "missing");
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
    std::string parts;  // in the pass parts' headers (see writeLayered)
    for (int p = 0; p < in.parts() && parts.empty(); ++p)
      if (const auto* a = in.header(p).findTypedAttribute<Imf::StringAttribute>("charmix:parts")) parts = a->value();
    if (parts.empty()) throw InputError(path, "header.charmix:parts", "missing");
    nlohmann::json names = nlohmann::json::parse(parts, nullptr, false);
    if (!names.is_array()) throw InputError(path, "header.charmix:parts", "is not a JSON list of names");
    for (const auto& name : names) {
      if (!name.is_string()) throw InputError(path, "header.charmix:parts", "is not a JSON list of names");
      f.partNames.push_back(name.get<std::string>());
    }
    // Ids back to part indices through the names' hashes.
    std::map<uint32_t, int> byId;
    for (size_t i = 0; i < f.partNames.size(); ++i) byId[cryptomatteBits(murmurHash3(f.partNames[i]))] = int(i);
    for (size_t i = 0; i < f.partCoverage.size(); i += 2) {
      float& id = f.partCoverage[i];
      if (id == 0) {
        id = -1;
        continue;
      }
      uint32_t bits;
      std::memcpy(&bits, &id, sizeof bits);
      auto it = byId.find(bits);
      if (it == byId.end())
        throw InputError(path, std::string("channel ") + kPartLayer, "holds an id of no name in charmix:parts");
      id = float(it->second);
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(path, "", std::string("cannot read as EXR: ") + e.what());
  }
  return f;
}

}  // namespace charmix
