#include "io/gltf_reader.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>

#include "core/base_colour.h"
#include "core/errors.h"
#include "core/sha256.h"
#include "io/file_bytes.h"

namespace charmix {
namespace {

namespace fs = std::filesystem;

// Images are needed only for colours: otherwise skip decoding (and tolerate missing
// texture files).
bool ignoreImage(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                 const unsigned char*, int, void*) {
  return true;
}

std::string firstLine(const std::string& s) {
  std::string t = s;
  while (!t.empty() && (t.back() == '\n' || t.back() == '\r' || t.back() == ' ')) t.pop_back();
  auto nl = t.find('\n');
  if (nl != std::string::npos) t = t.substr(0, nl);
  return t;
}

/// Images that could not be decoded, by index: the character keeps its factor colour.
struct ImageFailures {
  std::map<int, std::string> why;
  /// The model being loaded: its buffers are read before its images, and an image in a
  /// bufferView reaches the decoder as a pointer into one of them with the view's length,
  /// unchecked against the buffer's end.
  const tinygltf::Model* model = nullptr;
};

/// Whether [bytes, bytes + size) starts inside one of `model`'s buffers and runs past its
/// end (an image bufferView longer than its buffer).
bool pastItsBuffer(const tinygltf::Model* model, const unsigned char* bytes, size_t size) {
  if (!model) return false;
  const auto at = reinterpret_cast<std::uintptr_t>(bytes);
  for (const tinygltf::Buffer& b : model->buffers) {
    const auto lo = reinterpret_cast<std::uintptr_t>(b.data.data());
    const auto hi = lo + b.data.size();
    if (at >= lo && at <= hi) return size > hi - at;
  }
  return false;
}

/// Largest base-colour texture decoded, in texels (8192 x 8192; 768 MiB as linear floats):
/// a header claiming more is refused before the decoder allocates for it.
constexpr uint64_t kMaxTexels = uint64_t(1) << 26;

/// Width and height from a PNG or JPEG header; false when neither (the decoder decides).
bool imageSize(const unsigned char* b, size_t n, uint64_t* w, uint64_t* h) {
  auto be16 = [&](size_t i) { return uint64_t(b[i]) << 8 | b[i + 1]; };
  auto be32 = [&](size_t i) { return be16(i) << 16 | be16(i + 2); };
  if (n >= 24 && std::memcmp(b, "\x89PNG\r\n\x1a\n", 8) == 0) {
    *w = be32(16), *h = be32(20);
    return true;
  }
  if (n < 4 || b[0] != 0xFF || b[1] != 0xD8) return false;
  // JPEG: walk the marker segments to the first start-of-frame.
  for (size_t i = 2; i + 9 < n;) {
    if (b[i] != 0xFF) return false;
    const unsigned char m = b[i + 1];
    if (m == 0xFF) {
      ++i;
      continue;
    }
    if (m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC) {
      *h = be16(i + 5), *w = be16(i + 7);
      return true;
    }
    i += 2 + be16(i + 2);
  }
  return false;
}

// Decodes with tinygltf's own decoder (stb_image) but never fails the load: a texture is
// not worth a character.
bool decodeImage(tinygltf::Image* image, const int index, std::string*, std::string*, int reqWidth,
                 int reqHeight, const unsigned char* bytes, int size, void* user) {
  auto* failures = static_cast<ImageFailures*>(user);
  if (size > 0 && pastItsBuffer(failures->model, bytes, size_t(size))) {
    failures->why[index] = "its bufferView runs past the end of its buffer";
    return true;
  }
  uint64_t w0 = 0, h0 = 0;
  if (size > 0 && imageSize(bytes, size_t(size), &w0, &h0) && w0 * h0 > kMaxTexels) {
    failures->why[index] = std::to_string(w0) + " x " + std::to_string(h0) + " texels, more than the " +
                           std::to_string(kMaxTexels) + " charmix decodes";
    return true;
  }
  std::string e, w;
  if (!tinygltf::LoadImageData(image, index, &e, &w, reqWidth, reqHeight, bytes, size, nullptr)) {
    image->image.clear();
    image->width = image->height = 0;
    std::string msg = firstLine(e.empty() ? w : e);
    failures->why[index] = msg.empty() ? "cannot be decoded" : msg;
  }
  return true;
}

int componentSize(int componentType) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    default:
      return 0;
  }
}

int typeComponents(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return 1;
    case TINYGLTF_TYPE_VEC2:
      return 2;
    case TINYGLTF_TYPE_VEC3:
      return 3;
    case TINYGLTF_TYPE_VEC4:
      return 4;
    case TINYGLTF_TYPE_MAT4:
      return 16;
    default:
      return 0;
  }
}

/// Reads accessors with full bounds checks, so a malformed file is an InputError and
/// never an out-of-bounds read.
class AccessorReader {
 public:
  AccessorReader(const tinygltf::Model& model, const std::string& file)
      : model_(model), file_(file) {}

  /// Elements of accessor `index` as floats (normalised integers mapped to [0,1]/[-1,1]),
  /// `components` per element. `want` lists the allowed component counts.
  std::vector<double> floats(int index, std::initializer_list<int> want, int* components) const {
    const tinygltf::Accessor& a = accessor(index, want, components);
    const Span s = span(index, a, *components);
    std::vector<double> out(a.count * *components, 0.0);
    forEachComponent(a, s, *components, [&](size_t i, const unsigned char* p) {
      double v = 0;
      switch (a.componentType) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: {
          float f;
          std::memcpy(&f, p, 4);
          v = f;
          break;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
          v = a.normalized ? *p / 255.0 : *p;
          break;
        case TINYGLTF_COMPONENT_TYPE_BYTE:
          v = a.normalized ? std::max(*reinterpret_cast<const int8_t*>(p) / 127.0, -1.0)
                           : *reinterpret_cast<const int8_t*>(p);
          break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
          uint16_t u;
          std::memcpy(&u, p, 2);
          v = a.normalized ? u / 65535.0 : u;
          break;
        }
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
          int16_t s;
          std::memcpy(&s, p, 2);
          v = a.normalized ? std::max(s / 32767.0, -1.0) : s;
          break;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
          uint32_t u;
          std::memcpy(&u, p, 4);
          v = u;
          break;
        }
        default:
          throw InputError(file_, field(index), "unsupported componentType");
      }
      out[i] = v;
    });
    return out;
  }

  /// Elements of an integer accessor (indices, JOINTS_n).
  std::vector<uint32_t> ints(int index, std::initializer_list<int> want, int* components) const {
    const tinygltf::Accessor& a = accessor(index, want, components);
    if (a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT)
      throw InputError(file_, field(index), "integer data expected, found FLOAT");
    const Span s = span(index, a, *components);
    std::vector<uint32_t> out(a.count * *components, 0);
    forEachComponent(a, s, *components, [&](size_t i, const unsigned char* p) {
      switch (componentSize(a.componentType)) {
        case 1:
          out[i] = *p;
          break;
        case 2: {
          uint16_t u;
          std::memcpy(&u, p, 2);
          out[i] = u;
          break;
        }
        default: {
          uint32_t u;
          std::memcpy(&u, p, 4);
          out[i] = u;
        }
      }
    });
    return out;
  }

  size_t count(int index) const { return model_.accessors.at(index).count; }
  std::string field(int index) const { return "accessors[" + std::to_string(index) + "]"; }

 private:
  const tinygltf::Accessor& accessor(int index, std::initializer_list<int> want,
                                     int* components) const {
    if (index < 0 || index >= static_cast<int>(model_.accessors.size()))
      throw InputError(file_, field(index), "no such accessor");
    const tinygltf::Accessor& a = model_.accessors[index];
    int c = typeComponents(a.type);
    if (std::find(want.begin(), want.end(), c) == want.end())
      throw InputError(file_, field(index), "unexpected accessor type");
    if (componentSize(a.componentType) == 0)
      throw InputError(file_, field(index), "invalid componentType");
    if (a.sparse.isSparse)
      throw UnsupportedError(file_, field(index), "sparse accessors are not supported");
    *components = c;
    return a;
  }

  /// Where an accessor's elements lie, validated with overflow-safe arithmetic before
  /// anything is allocated for them.
  struct Span {
    const unsigned char* base = nullptr;  // null: no bufferView, all elements zero
    size_t stride = 0;
    size_t csize = 0;
  };

  Span span(int index, const tinygltf::Accessor& a, int components) const {
    Span s;
    s.csize = componentSize(a.componentType);
    const size_t elem = s.csize * components;
    // A count larger than any buffer could hold is refused before the element count is
    // multiplied out, so neither the product nor the allocation can overflow.
    constexpr size_t kMaxBytes = size_t(1) << 40;
    if (a.count > kMaxBytes / elem)
      throw InputError(file_, field(index) + ".count",
                       std::to_string(a.count) + " elements is more than any buffer holds");
    if (a.count == 0) return s;
    if (a.bufferView < 0) {
      // glTF: all zeros. There is no buffer to bound the count, so cap it by the largest
      // buffer in the file (a zero-filled accessor longer than every buffer is not a mesh).
      size_t largest = 0;
      for (const auto& b : model_.buffers) largest = std::max(largest, b.data.size());
      if (a.count * elem > std::max<size_t>(largest, size_t(1) << 20))
        throw InputError(file_, field(index) + ".count",
                         "a zero-filled accessor larger than every buffer in the file");
      return s;
    }
    if (a.bufferView >= static_cast<int>(model_.bufferViews.size()))
      throw InputError(file_, field(index) + ".bufferView", "no such bufferView");
    const std::string viewField = "bufferViews[" + std::to_string(a.bufferView) + "]";
    const tinygltf::BufferView& view = model_.bufferViews[a.bufferView];
    if (view.buffer < 0 || view.buffer >= static_cast<int>(model_.buffers.size()))
      throw InputError(file_, viewField + ".buffer", "no such buffer");
    const tinygltf::Buffer& buffer = model_.buffers[view.buffer];
    s.stride = view.byteStride ? view.byteStride : elem;
    if (s.stride < elem)
      throw InputError(file_, viewField + ".byteStride", "smaller than the element size");
    const size_t size = buffer.data.size();
    if (view.byteOffset > size || view.byteLength > size - view.byteOffset)
      throw InputError(file_, viewField,
                       "runs past the end of buffer " + std::to_string(view.buffer));
    // need = byteOffset + stride * (count - 1) + elem <= byteLength, without overflow.
    const size_t len = view.byteLength;
    bool fits = a.byteOffset <= len && elem <= len - a.byteOffset;
    if (fits) {
      const size_t room = len - a.byteOffset - elem;
      fits = (a.count - 1) <= room / s.stride;
    }
    if (!fits)
      throw InputError(file_, field(index),
                       "runs past the end of its bufferView (" + std::to_string(a.count) +
                           " elements of " + std::to_string(elem) + " bytes, stride " +
                           std::to_string(s.stride) + ", offset " +
                           std::to_string(a.byteOffset) + ", view " + std::to_string(len) +
                           " bytes)");
    s.base = buffer.data.data() + view.byteOffset + a.byteOffset;
    return s;
  }

  template <class F>
  void forEachComponent(const tinygltf::Accessor& a, const Span& s, int components,
                        F&& f) const {
    if (!s.base) return;
    for (size_t e = 0; e < a.count; ++e)
      for (int k = 0; k < components; ++k)
        f(e * components + k, s.base + e * s.stride + k * s.csize);
  }

  const tinygltf::Model& model_;
  std::string file_;
};

Trs nodeTrs(const tinygltf::Node& n) {
  Trs t;
  if (n.translation.size() == 3) t.translation = {n.translation[0], n.translation[1], n.translation[2]};
  if (n.rotation.size() == 4) t.rotation = {n.rotation[0], n.rotation[1], n.rotation[2], n.rotation[3]};
  if (n.scale.size() == 3) t.scale = {n.scale[0], n.scale[1], n.scale[2]};
  return t;
}

bool allowOutside() {
  const char* v = std::getenv("CHARMIX_ALLOW_OUTSIDE_URIS");
  return v && *v && std::string(v) != "0";
}

// tinygltf's own file access expands `~` and shell words and reads any path a uri names;
// these read only regular files, through the same capped reader as every other input,
// and keep a model's side files inside its folder (a uri of enough `../` would otherwise
// carry any file's bytes into the stage outputs).
struct SideFiles {
  fs::path folder;  // canonical folder of the model
  // An empty side file is unreadable, so an empty image leaves the factor colour (tinygltf
  // refuses the whole model for an empty image, but not for a missing one).
  bool refuseEmpty = false;
  std::string refused;  // the error tinygltf's message loses, reported by loadModel
};

bool sideFileExists(const std::string& path, void*) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

std::string sideFileExpand(const std::string& path, void*) { return path; }

bool sideFileRead(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                  void* user) {
  auto* side = static_cast<SideFiles*>(user);
  std::error_code ec;
  const fs::path real = fs::weakly_canonical(path, ec);
  if (ec) {
    if (err) *err += "cannot resolve " + path;
    return false;
  }
  if (!allowOutside()) {
    auto rel = real.lexically_relative(side->folder);
    if (rel.empty() || *rel.begin() == "..") {
      side->refused = "buffer uri '" + path + "' leaves the model's folder (set " +
                      "CHARMIX_ALLOW_OUTSIDE_URIS=1 to allow it)";
      if (err) *err += side->refused;
      return false;
    }
  }
  try {
    *out = readFileBytes(real.string());
  } catch (const InputError& e) {
    side->refused = std::string("buffer uri: ") + e.what();
    if (err) *err += side->refused;
    return false;
  }
  if (side->refuseEmpty && out->empty()) {
    if (err) *err += path + " is empty";
    return false;
  }
  return true;
}

bool sideFileWrite(std::string* err, const std::string&, const std::vector<unsigned char>&,
                   void*) {
  if (err) *err += "charmix never writes through the glTF reader";
  return false;
}

void loadModel(const std::string& path, const std::vector<unsigned char>& bytes,
               tinygltf::Model* model, ImageFailures* images) {
  tinygltf::TinyGLTF loader;
  if (images) images->model = model;
  if (images) loader.SetImageLoader(decodeImage, images);
  else loader.SetImageLoader(ignoreImage, nullptr);
  SideFiles side;
  side.refuseEmpty = images != nullptr;
  std::error_code ec;
  side.folder = fs::weakly_canonical(fs::absolute(path, ec).parent_path(), ec);
  loader.SetFsCallbacks({sideFileExists, sideFileExpand, sideFileRead, sideFileWrite, &side});
  std::string err, warn;
  std::string base = fs::path(path).parent_path().string();
  bool isGlb = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  bool ok;
  if (isGlb) {
    ok = loader.LoadBinaryFromMemory(model, &err, &warn, bytes.data(),
                                     static_cast<unsigned>(bytes.size()), base);
  } else {
    ok = loader.LoadASCIIFromString(model, &err, &warn,
                                    reinterpret_cast<const char*>(bytes.data()),
                                    static_cast<unsigned>(bytes.size()), base);
  }
  if (!ok && !side.refused.empty()) throw InputError(path, "buffers", side.refused);
  if (!ok) {
    std::string msg = firstLine(err.empty() ? warn : err);
    if (msg.empty()) msg = "not a valid glTF file";
    throw InputError(path, "", (isGlb ? "invalid .glb: " : "invalid glTF: ") + msg);
  }
}

/// Per glTF material: its index in Character::materials and its KHR_texture_transform
/// (u' = a u + b v + c, v' = d u + e v + f), applied to the texture coordinates as read.
struct ColourSources {
  struct Uv {
    double a = 1, b = 0, c = 0, d = 0, e = 1, f = 0;
  };
  std::vector<Uv> transform;
};

double numberOr(const tinygltf::Value& v, double fallback) {
  return v.IsNumber() ? v.GetNumberAsDouble() : fallback;
}

std::string imageName(const tinygltf::Model& model, int i) {
  std::string n = "images[" + std::to_string(i) + "]";
  const tinygltf::Image& im = model.images[i];
  if (!im.name.empty()) n += " '" + im.name + "'";
  else if (!im.uri.empty() && im.uri.rfind("data:", 0) != 0) n += " '" + im.uri + "'";
  return n;
}

/// The base colour of every material, and every base-colour texture decoded into linear
/// light. Whatever cannot be read leaves the factor colour and one warning line.
ColourSources readColourSources(const tinygltf::Model& model, const std::string& path,
                                const ImageFailures& failures, Character& ch) {
  ColourSources out;
  std::map<int, int> textureOf;  // glTF texture -> Character::textures, or -1
  auto warn = [&](const std::string& what) { ch.warnings.push_back(path + ": " + what); };
  auto texture = [&](int ti, const std::string& field) -> int {
    auto found = textureOf.find(ti);
    if (found != textureOf.end()) return found->second;
    int& slot = textureOf[ti];
    slot = -1;
    if (ti < 0 || ti >= static_cast<int>(model.textures.size())) {
      warn(field + ": no such texture; the factor colour is used");
      return -1;
    }
    const tinygltf::Texture& t = model.textures[ti];
    if (t.source < 0 || t.source >= static_cast<int>(model.images.size())) {
      std::string ext;
      for (const auto& [name, value] : t.extensions) ext += (ext.empty() ? "" : ", ") + name;
      warn("textures[" + std::to_string(ti) + "]: " +
           (ext.empty() ? std::string("no image")
                        : "its image is given only by " + ext + ", which charmix does not read") +
           "; the factor colour is used");
      return -1;
    }
    const tinygltf::Image& im = model.images[t.source];
    auto failed = failures.why.find(t.source);
    if (failed != failures.why.end()) {
      warn(imageName(model, t.source) + ": " + failed->second + "; the factor colour is used");
      return -1;
    }
    const int bytesPer = im.bits == 16 ? 2 : 1;
    if (im.image.empty() || im.width < 1 || im.height < 1 || im.component < 1 ||
        (im.bits != 8 && im.bits != 16) ||
        im.image.size() < size_t(im.width) * im.height * im.component * bytesPer) {
      warn(imageName(model, t.source) + ": missing or unreadable; the factor colour is used");
      return -1;
    }
    Texture tex;
    tex.name = imageName(model, t.source);
    tex.width = im.width;
    tex.height = im.height;
    tex.texels.resize(size_t(im.width) * im.height * 3);
    std::array<float, 256> lut;
    for (int i = 0; i < 256; ++i) lut[i] = static_cast<float>(srgbToLinear(i / 255.0));
    const size_t texels = size_t(im.width) * im.height;
    for (size_t p = 0; p < texels; ++p)
      for (int c = 0; c < 3; ++c) {
        // Grey images (one or two channels) repeat their one colour channel.
        const int src = im.component >= 3 ? c : 0;
        const size_t at = p * im.component + src;
        float v;
        if (bytesPer == 1) {
          v = lut[im.image[at]];
        } else {
          uint16_t u;
          std::memcpy(&u, &im.image[at * 2], 2);
          v = static_cast<float>(srgbToLinear(u / 65535.0));
        }
        tex.texels[p * 3 + c] = v;
      }
    if (t.sampler >= 0 && t.sampler < static_cast<int>(model.samplers.size())) {
      const tinygltf::Sampler& s = model.samplers[t.sampler];
      auto wrap = [](int mode) {
        if (mode == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT) return TextureWrap::MirroredRepeat;
        if (mode == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE) return TextureWrap::ClampToEdge;
        return TextureWrap::Repeat;
      };
      tex.wrapS = wrap(s.wrapS);
      tex.wrapT = wrap(s.wrapT);
      if (s.magFilter >= 0) {
        tex.nearest = s.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST;
      } else {
        tex.nearest = s.minFilter == TINYGLTF_TEXTURE_FILTER_NEAREST ||
                      s.minFilter == TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST ||
                      s.minFilter == TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_LINEAR;
      }
    }
    slot = static_cast<int>(ch.textures.size());
    ch.textures.push_back(std::move(tex));
    return slot;
  };
  for (size_t mi = 0; mi < model.materials.size(); ++mi) {
    const tinygltf::Material& m = model.materials[mi];
    const std::string field = "materials[" + std::to_string(mi) + "]";
    BaseColourMaterial bm;
    bm.name = m.name;
    bm.unlit = m.extensions.count("KHR_materials_unlit") > 0;
    const auto& f = m.pbrMetallicRoughness.baseColorFactor;
    if (f.size() >= 3) {
      for (int c = 0; c < 3; ++c) bm.factor[c] = std::isfinite(f[c]) ? std::clamp(f[c], 0.0, 1.0) : 1.0;
    }
    ColourSources::Uv uv;
    const tinygltf::TextureInfo& info = m.pbrMetallicRoughness.baseColorTexture;
    if (info.index >= 0) {
      bm.texture = texture(info.index, field + ".pbrMetallicRoughness.baseColorTexture");
      bm.texCoord = std::max(info.texCoord, 0);
      auto tt = info.extensions.find("KHR_texture_transform");
      if (tt != info.extensions.end() && tt->second.IsObject()) {
        const tinygltf::Value& x = tt->second;
        double ox = 0, oy = 0, sx = 1, sy = 1;
        if (x.Has("offset") && x.Get("offset").IsArray() && x.Get("offset").ArrayLen() == 2)
          ox = numberOr(x.Get("offset").Get(0), 0), oy = numberOr(x.Get("offset").Get(1), 0);
        if (x.Has("scale") && x.Get("scale").IsArray() && x.Get("scale").ArrayLen() == 2)
          sx = numberOr(x.Get("scale").Get(0), 1), sy = numberOr(x.Get("scale").Get(1), 1);
        const double r = x.Has("rotation") ? numberOr(x.Get("rotation"), 0) : 0;
        if (x.Has("texCoord")) bm.texCoord = std::max(0, static_cast<int>(numberOr(x.Get("texCoord"), 0)));
        // glTF's T * R * S, R = [cos sin; -sin cos].
        uv.a = std::cos(r) * sx, uv.b = std::sin(r) * sy, uv.c = ox;
        uv.d = -std::sin(r) * sx, uv.e = std::cos(r) * sy, uv.f = oy;
      }
    }
    ch.materials.push_back(bm);
    out.transform.push_back(uv);
  }
  return out;
}

/// One primitive's material, texture coordinates and COLOR_0, appended per vertex. An
/// attribute that cannot be read is left out with a warning: colour never fails a load.
void readPrimitiveColours(const AccessorReader& acc, const std::string& path, const std::string& primField,
                          const tinygltf::Primitive& prim, size_t nv, const ColourSources& sources,
                          Character& ch) {
  RestMesh& mesh = ch.mesh;
  const int material = prim.material >= 0 && prim.material < static_cast<int>(ch.materials.size())
                           ? prim.material : -1;
  const int texCoord = material >= 0 ? ch.materials[material].texCoord : 0;
  std::vector<double> uv, colour;
  int uvComps = 0, colourComps = 0;
  auto attribute = [&](const std::string& name, std::initializer_list<int> want, int* comps,
                       std::vector<double>& out) {
    auto it = prim.attributes.find(name);
    if (it == prim.attributes.end()) return;
    try {
      out = acc.floats(it->second, want, comps);
    } catch (const std::exception& e) {
      ch.warnings.push_back(path + ": " + primField + ".attributes." + name + ": " + firstLine(e.what()) +
                            "; left out of the base colour");
      out.clear();
      return;
    }
    if (out.size() != nv * size_t(*comps)) {
      ch.warnings.push_back(path + ": " + primField + ".attributes." + name +
                            ": count differs from POSITION; left out of the base colour");
      out.clear();
    }
  };
  if (material >= 0 && ch.materials[material].texture >= 0)
    attribute("TEXCOORD_" + std::to_string(texCoord), {2}, &uvComps, uv);
  attribute("COLOR_0", {3, 4}, &colourComps, colour);
  const ColourSources::Uv t = material >= 0 ? sources.transform[material] : ColourSources::Uv{};
  for (size_t v = 0; v < nv; ++v) {
    mesh.materials.push_back(material);
    std::array<float, 2> st{0.f, 0.f};
    if (!uv.empty()) {
      const double u = uv[v * 2], w = uv[v * 2 + 1];
      st = {static_cast<float>(t.a * u + t.b * w + t.c), static_cast<float>(t.d * u + t.e * w + t.f)};
    }
    mesh.texcoords.push_back(st);
    Vec3 c{1, 1, 1};
    if (!colour.empty())
      for (int k = 0; k < 3; ++k) {
        const double x = colour[v * colourComps + k];
        c[k] = std::isfinite(x) ? std::clamp(x, 0.0, 1.0) : 1.0;
      }
    mesh.vertexColours.push_back(c);
  }
}

}  // namespace

Character readGltfCharacter(const std::string& path, bool colours) {
  std::vector<unsigned char> bytes = readFileBytes(path);
  if (bytes.empty()) throw InputError(path, "", "file is empty");

  tinygltf::Model model;
  ImageFailures imageFailures;
  loadModel(path, bytes, &model, colours ? &imageFailures : nullptr);
  AccessorReader acc(model, path);

  Character ch;
  ch.name = fs::path(path).stem().string();
  ch.source.file = path;
  ch.source.format = (bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0) ? "glb" : "gltf";
  {
    Sha256 h;
    h.update(bytes.data(), bytes.size());
    for (const auto& b : model.buffers) {
      if (b.uri.empty() || b.uri.rfind("data:", 0) == 0) continue;
      ch.source.sideFiles.push_back(b.uri);
      h.update(b.data.data(), b.data.size());
    }
    ch.source.sha256 = h.hexDigest();
  }

  // --- node graph: parents, cycle check, rest world matrices
  const int nodeCount = static_cast<int>(model.nodes.size());
  ch.nodes.resize(nodeCount);
  for (int i = 0; i < nodeCount; ++i) {
    const tinygltf::Node& n = model.nodes[i];
    SceneNode& s = ch.nodes[i];
    s.name = n.name;
    if (n.matrix.size() == 16) {
      s.hasMatrix = true;
      s.matrix = Mat4::fromColumnMajor(n.matrix.data());
      s.trs = decompose(s.matrix);
    } else {
      s.trs = nodeTrs(n);
    }
    std::string field = "nodes[" + std::to_string(i) + "]";
    if (!isFinite(s.hasMatrix ? s.matrix : toMat4(s.trs)))
      throw InputError(path, field, "non-finite transform");
  }
  for (int i = 0; i < nodeCount; ++i) {
    for (int c : model.nodes[i].children) {
      std::string field = "nodes[" + std::to_string(i) + "].children";
      if (c < 0 || c >= nodeCount) throw InputError(path, field, "no such node " + std::to_string(c));
      if (c == i) throw InputError(path, field, "node is its own child (cycle)");
      if (ch.nodes[c].parent >= 0)
        throw InputError(path, field,
                         "node " + std::to_string(c) + " has two parents (" +
                             std::to_string(ch.nodes[c].parent) + " and " + std::to_string(i) +
                             "), or the node graph has a cycle");
      ch.nodes[c].parent = i;
    }
  }
  {
    // Each node has one parent, so a cycle is a walk up that meets itself; walks stop at
    // nodes already known to reach a root, which keeps this linear in the node count.
    std::vector<char> state(nodeCount, 0);  // 0 unseen, 1 on the current walk, 2 reaches a root
    std::vector<int> walk;
    for (int i = 0; i < nodeCount; ++i) {
      walk.clear();
      int p = i;
      for (; p >= 0 && state[p] == 0; p = ch.nodes[p].parent) {
        state[p] = 1;
        walk.push_back(p);
      }
      if (p >= 0 && state[p] == 1)
        throw InputError(path, "nodes[" + std::to_string(p) + "]",
                         "the node graph has a cycle through this node");
      for (int n : walk) state[n] = 2;
    }
  }
  // World matrices walking up to the nearest computed ancestor and back down: iterative,
  // because a file's node chain can be deeper than any call stack.
  std::vector<Mat4> world(nodeCount);
  {
    std::vector<char> done(nodeCount, 0);
    std::vector<int> path;
    for (int i = 0; i < nodeCount; ++i) {
      path.clear();
      for (int p = i; p >= 0 && !done[p]; p = ch.nodes[p].parent) path.push_back(p);
      for (auto it = path.rbegin(); it != path.rend(); ++it) {
        const SceneNode& n = ch.nodes[*it];
        Mat4 local = n.hasMatrix ? n.matrix : toMat4(n.trs);
        world[*it] = n.parent >= 0 ? world[n.parent] * local : local;
        done[*it] = 1;
      }
    }
  }

  // --- joints: union over skins, ordered depth-first so parents precede children
  if (model.skins.empty())
    throw InputError(path, "skins", "no skin: the file has no rigged character");
  ch.skins = static_cast<int>(model.skins.size());
  std::vector<char> isJoint(nodeCount, 0);
  for (size_t s = 0; s < model.skins.size(); ++s) {
    const auto& joints = model.skins[s].joints;
    if (joints.empty())
      throw InputError(path, "skins[" + std::to_string(s) + "].joints", "skin has no joints");
    for (int j : joints) {
      if (j < 0 || j >= nodeCount)
        throw InputError(path, "skins[" + std::to_string(s) + "].joints",
                         "no such node " + std::to_string(j));
      isJoint[j] = 1;
    }
  }
  std::vector<std::vector<int>> kids(nodeCount);
  std::vector<int> topNodes;
  for (int i = 0; i < nodeCount; ++i) {
    if (ch.nodes[i].parent < 0) topNodes.push_back(i);
  }
  for (int i = 0; i < nodeCount; ++i)
    for (int c : model.nodes[i].children) kids[i].push_back(c);

  Skeleton& sk = ch.skeleton;
  // Depth-first, children in file order, with an explicit stack (no recursion over the
  // input's depth).
  {
    std::vector<std::pair<int, int>> stack;  // (node, bone of its nearest joint ancestor)
    for (auto r = topNodes.rbegin(); r != topNodes.rend(); ++r) stack.push_back({*r, -1});
    while (!stack.empty()) {
      auto [node, parentBone] = stack.back();
      stack.pop_back();
      int me = parentBone;
      if (isJoint[node]) {
        Bone b;
        b.node = node;
        b.parent = parentBone;
        b.head = world[node].translation();
        me = sk.size();
        if (parentBone >= 0) sk.bones[parentBone].children.push_back(me);
        sk.bones.push_back(b);
        ch.nodes[node].bone = me;
      }
      for (auto c = kids[node].rbegin(); c != kids[node].rend(); ++c) stack.push_back({*c, me});
    }
  }

  // Deterministic unique names: glTF name, else node_<index>; repeats get #2, #3, ...
  {
    std::set<std::string> used;
    for (Bone& b : sk.bones) {
      std::string base = ch.nodes[b.node].name;
      if (base.empty()) base = "node_" + std::to_string(b.node);
      std::string name = base;
      for (int k = 2; used.count(name); ++k) name = base + "#" + std::to_string(k);
      used.insert(name);
      b.name = name;
      if (!isFinite(b.head))
        throw InputError(path, "nodes[" + std::to_string(b.node) + "]", "non-finite joint position");
    }
  }

  // --- geometry
  struct Raw {
    int bone;
    double weight;
    Vec3 rest;
  };
  auto addInfluence = [](SkinInfluences& inf, std::vector<Raw>& acc) {
    std::sort(acc.begin(), acc.end(), [](const Raw& a, const Raw& b) {
      return a.weight != b.weight ? a.weight > b.weight : a.bone < b.bone;
    });
    double sum = 0;
    int n = std::min<int>(kMaxInfluences, static_cast<int>(acc.size()));
    for (int i = 0; i < n; ++i) sum += acc[i].weight;
    for (int i = 0; i < n; ++i) {
      inf.bone[i] = acc[i].bone;
      inf.weight[i] = static_cast<float>(acc[i].weight / sum);
      inf.rest[i] = acc[i].rest;
    }
  };
  // Nearest joint at or above a node, as a bone index.
  auto jointAbove = [&](int node) {
    for (int p = node; p >= 0; p = ch.nodes[p].parent)
      if (ch.nodes[p].bone >= 0) return ch.nodes[p].bone;
    return -1;
  };

  ColourSources palette;
  if (colours) palette = readColourSources(model, path, imageFailures, ch);

  RestMesh& mesh = ch.mesh;
  for (int ni = 0; ni < nodeCount; ++ni) {
    const tinygltf::Node& node = model.nodes[ni];
    if (node.mesh < 0) continue;
    std::string nodeField = "nodes[" + std::to_string(ni) + "]";
    if (node.mesh >= static_cast<int>(model.meshes.size()))
      throw InputError(path, nodeField + ".mesh", "no such mesh");
    const bool skinned = node.skin >= 0;
    int rigidBone = -1;
    std::vector<Mat4> jointMatrices;
    std::vector<int> jointBone;
    if (skinned) {
      if (node.skin >= static_cast<int>(model.skins.size()))
        throw InputError(path, nodeField + ".skin", "no such skin");
      const tinygltf::Skin& skin = model.skins[node.skin];
      std::string skinField = "skins[" + std::to_string(node.skin) + "]";
      std::vector<double> ibm;
      if (skin.inverseBindMatrices >= 0) {
        int comps;
        ibm = acc.floats(skin.inverseBindMatrices, {16}, &comps);
        if (acc.count(skin.inverseBindMatrices) < skin.joints.size())
          throw InputError(path, skinField + ".inverseBindMatrices",
                           "fewer matrices than joints");
      }
      for (size_t j = 0; j < skin.joints.size(); ++j) {
        Mat4 ib;
        if (!ibm.empty()) ib = Mat4::fromColumnMajor(&ibm[j * 16]);
        if (!isFinite(ib))
          throw InputError(path, skinField + ".inverseBindMatrices", "non-finite matrix");
        jointMatrices.push_back(world[skin.joints[j]] * ib);
        jointBone.push_back(ch.nodes[skin.joints[j]].bone);
      }
    } else {
      rigidBone = jointAbove(ni);
      if (rigidBone < 0) continue;  // scenery: not part of the character
      ++ch.rigidMeshes;
    }

    const tinygltf::Mesh& m = model.meshes[node.mesh];
    for (size_t pi = 0; pi < m.primitives.size(); ++pi) {
      const tinygltf::Primitive& prim = m.primitives[pi];
      std::string primField = "meshes[" + std::to_string(node.mesh) + "].primitives[" +
                              std::to_string(pi) + "]";
      int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
      if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
          mode != TINYGLTF_MODE_TRIANGLE_FAN)
        continue;  // points and lines carry no surface
      auto posIt = prim.attributes.find("POSITION");
      if (posIt == prim.attributes.end())
        throw InputError(path, primField + ".attributes", "no POSITION");
      int comps;
      std::vector<double> pos = acc.floats(posIt->second, {3}, &comps);
      const size_t nv = pos.size() / 3;
      for (size_t k = 0; k < pos.size(); ++k)
        if (!std::isfinite(pos[k]))
          throw InputError(path, acc.field(posIt->second),
                           "POSITION has a non-finite value at vertex " + std::to_string(k / 3));

      std::vector<uint32_t> joints[2];
      std::vector<double> weights[2];
      int jointComps[2] = {0, 0};
      if (skinned) {
        for (int set = 0; set < 2; ++set) {
          auto j = prim.attributes.find("JOINTS_" + std::to_string(set));
          auto w = prim.attributes.find("WEIGHTS_" + std::to_string(set));
          if (j == prim.attributes.end() || w == prim.attributes.end()) {
            if (set == 0)
              throw InputError(path, primField + ".attributes",
                               "skinned mesh without JOINTS_0/WEIGHTS_0");
            break;
          }
          int wc;
          joints[set] = acc.ints(j->second, {4}, &jointComps[set]);
          weights[set] = acc.floats(w->second, {4}, &wc);
          if (joints[set].size() != nv * 4 || weights[set].size() != nv * 4)
            throw InputError(path, primField + ".attributes",
                             "JOINTS_" + std::to_string(set) + "/WEIGHTS_" +
                                 std::to_string(set) + " count differs from POSITION");
        }
      }

      const int base = static_cast<int>(mesh.positions.size());
      for (size_t v = 0; v < nv; ++v) {
        Vec3 p{pos[v * 3], pos[v * 3 + 1], pos[v * 3 + 2]};
        SkinInfluences inf;
        if (skinned) {
          std::vector<Raw> accum;
          Mat4 blended;
          for (auto& c : blended.m) c = {0, 0, 0, 0};
          double wsum = 0;
          for (int set = 0; set < 2; ++set) {
            if (joints[set].empty()) continue;
            for (int k = 0; k < 4; ++k) {
              double w = weights[set][v * 4 + k];
              if (!(w > 0)) continue;
              uint32_t j = joints[set][v * 4 + k];
              if (j >= jointMatrices.size())
                throw InputError(path, primField + ".attributes.JOINTS_" + std::to_string(set),
                                 "joint index " + std::to_string(j) + " past the skin's " +
                                     std::to_string(jointMatrices.size()) + " joints");
              for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r) blended.m[c][r] += w * jointMatrices[j].m[c][r];
              wsum += w;
              int bone = jointBone[j];
              auto it = std::find_if(accum.begin(), accum.end(),
                                     [&](const Raw& e) { return e.bone == bone; });
              if (it == accum.end())
                accum.push_back({bone, w, transformPoint(jointMatrices[j], p)});
              else
                it->weight += w;
            }
          }
          if (wsum <= 0) {
            // No weight at all (invalid, but seen in the wild): ride rigidly with the
            // skin's first joint.
            accum.push_back({jointBone[0], 1.0, transformPoint(jointMatrices[0], p)});
            mesh.positions.push_back(accum.back().rest);
          } else {
            for (auto& c : blended.m)
              for (double& x : c) x /= wsum;  // renormalise
            mesh.positions.push_back(transformPoint(blended, p));
          }
          addInfluence(inf, accum);
        } else {
          inf.bone[0] = rigidBone;
          inf.weight[0] = 1.f;
          mesh.positions.push_back(transformPoint(world[ni], p));
          inf.rest[0] = mesh.positions.back();
        }
        mesh.influences.push_back(inf);
      }

      if (colours) readPrimitiveColours(acc, path, primField, prim, nv, palette, ch);

      std::vector<uint32_t> idx;
      if (prim.indices >= 0) {
        int ic;
        idx = acc.ints(prim.indices, {1}, &ic);
      } else {
        idx.resize(nv);
        for (size_t k = 0; k < nv; ++k) idx[k] = static_cast<uint32_t>(k);
      }
      for (uint32_t i : idx)
        if (i >= nv)
          throw InputError(path, acc.field(prim.indices),
                           "index " + std::to_string(i) + " past the " + std::to_string(nv) +
                               " vertices");
      auto addTri = [&](uint32_t a, uint32_t b, uint32_t c) {
        if (a == b || b == c || a == c) return;
        mesh.triangles.push_back({base + static_cast<int>(a), base + static_cast<int>(b),
                                  base + static_cast<int>(c)});
      };
      if (mode == TINYGLTF_MODE_TRIANGLES) {
        for (size_t k = 0; k + 2 < idx.size(); k += 3) addTri(idx[k], idx[k + 1], idx[k + 2]);
      } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        for (size_t k = 0; k + 2 < idx.size(); ++k)
          k % 2 ? addTri(idx[k + 1], idx[k], idx[k + 2]) : addTri(idx[k], idx[k + 1], idx[k + 2]);
      } else {
        for (size_t k = 1; k + 1 < idx.size(); ++k) addTri(idx[0], idx[k], idx[k + 1]);
      }
    }
  }
  if (mesh.positions.empty())
    throw InputError(path, "meshes", "the skin has no geometry: no skinned or joint-parented mesh");
  if (colours) computeVertexBaseColours(ch);
  for (const Vec3& p : mesh.positions)
    if (!isFinite(p)) throw InputError(path, "skins", "skinning produced non-finite positions");

  // --- clips
  for (size_t ai = 0; ai < model.animations.size(); ++ai) {
    const tinygltf::Animation& anim = model.animations[ai];
    std::string animField = "animations[" + std::to_string(ai) + "]";
    Clip clip;
    clip.name = anim.name;
    clip.index = static_cast<int>(ai);
    double tmin = 1e300, tmax = -1e300;
    for (size_t ci = 0; ci < anim.channels.size(); ++ci) {
      const tinygltf::AnimationChannel& chn = anim.channels[ci];
      std::string chField = animField + ".channels[" + std::to_string(ci) + "]";
      Channel c;
      if (chn.target_path == "translation") {
        c.path = ChannelPath::Translation;
      } else if (chn.target_path == "rotation") {
        c.path = ChannelPath::Rotation;
      } else if (chn.target_path == "scale") {
        c.path = ChannelPath::Scale;
      } else {
        continue;  // morph weights do not move bones
      }
      if (chn.target_node < 0 || chn.target_node >= nodeCount)
        throw InputError(path, chField + ".target.node", "no such node");
      if (chn.sampler < 0 || chn.sampler >= static_cast<int>(anim.samplers.size()))
        throw InputError(path, chField + ".sampler", "no such sampler");
      const tinygltf::AnimationSampler& s = anim.samplers[chn.sampler];
      c.node = chn.target_node;
      if (s.interpolation == "STEP")
        c.interpolation = Interpolation::Step;
      else if (s.interpolation == "CUBICSPLINE")
        c.interpolation = Interpolation::CubicSpline;
      else
        c.interpolation = Interpolation::Linear;
      int tc, vc;
      std::vector<double> times = acc.floats(s.input, {1}, &tc);
      std::vector<double> vals =
          acc.floats(s.output, {c.path == ChannelPath::Rotation ? 4 : 3}, &vc);
      size_t keys = times.size();
      size_t perKey = (c.interpolation == Interpolation::CubicSpline ? 3 : 1) * vc;
      if (keys == 0) throw InputError(path, acc.field(s.input), "sampler has no keys");
      if (vals.size() != keys * perKey)
        throw InputError(path, acc.field(s.output),
                         "sampler output count does not match its " + std::to_string(keys) +
                             " input times");
      for (size_t k = 0; k < keys; ++k) {
        if (!std::isfinite(times[k]) || (k > 0 && times[k] < times[k - 1]))
          throw InputError(path, acc.field(s.input), "key times must be finite and increasing");
      }
      for (double v : vals)
        if (!std::isfinite(v)) throw InputError(path, acc.field(s.output), "non-finite key value");
      c.times.assign(times.begin(), times.end());
      c.values.assign(vals.begin(), vals.end());
      tmin = std::min(tmin, times.front());
      tmax = std::max(tmax, times.back());
      clip.channels.push_back(std::move(c));
    }
    if (clip.channels.empty()) continue;
    clip.start = tmin;
    clip.duration = tmax - tmin;
    ch.clips.push_back(std::move(clip));
  }
  return ch;
}

}  // namespace charmix
