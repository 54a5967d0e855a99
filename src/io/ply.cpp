#include "io/ply.h"

#include <cmath>
#include <cstring>
#include <sstream>

#include "core/errors.h"
#include "io/file_bytes.h"

namespace charmix {

void writePly(const std::string& path, const PlyMesh& m, const std::string& comment) {
  const bool colors = m.colors.size() == m.positions.size() && !m.colors.empty();
  const bool labels = m.labels.size() == m.positions.size() && !m.labels.empty();
  std::ostringstream h;
  h << "ply\nformat binary_little_endian 1.0\n" << kPlyMarker << " " << comment << "\n";
  h << "element vertex " << m.positions.size() << "\n";
  h << "property float x\nproperty float y\nproperty float z\n";
  if (colors) h << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (labels) h << "property int bone\n";
  h << "element face " << m.triangles.size() << "\n";
  h << "property list uchar int vertex_indices\nend_header\n";
  std::string out = h.str();
  auto put = [&out](const void* p, size_t n) { out.append(static_cast<const char*>(p), n); };
  for (size_t i = 0; i < m.positions.size(); ++i) {
    float v[3] = {float(m.positions[i].x), float(m.positions[i].y), float(m.positions[i].z)};
    put(v, sizeof v);
    if (colors) put(m.colors[i].data(), 3);
    if (labels) put(&m.labels[i], 4);
  }
  for (const auto& t : m.triangles) {
    unsigned char three = 3;
    put(&three, 1);
    put(t.data(), 12);
  }
  writeFileAtomic(path, out);
}

namespace {

struct Property {
  std::string name, type, countType;  // countType non-empty for lists
};

int typeSize(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32")
    return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

double readBinary(const unsigned char* p, const std::string& t) {
  auto get = [p](auto v) {
    std::memcpy(&v, p, sizeof v);
    return static_cast<double>(v);
  };
  if (t == "char" || t == "int8") return get(int8_t{});
  if (t == "uchar" || t == "uint8") return get(uint8_t{});
  if (t == "short" || t == "int16") return get(int16_t{});
  if (t == "ushort" || t == "uint16") return get(uint16_t{});
  if (t == "int" || t == "int32") return get(int32_t{});
  if (t == "uint" || t == "uint32") return get(uint32_t{});
  if (t == "float" || t == "float32") return get(float{});
  return get(double{});
}

}  // namespace

PlyMesh readPly(const std::string& path) {
  std::vector<unsigned char> bytes = readFileBytes(path);
  std::string text(bytes.begin(), bytes.end());
  size_t end = text.find("end_header\n");
  if (text.rfind("ply", 0) != 0 || end == std::string::npos)
    throw InputError(path, "header", "not a PLY file");
  std::istringstream hs(text.substr(0, end));
  std::string line, format;
  struct Element {
    std::string name;
    size_t count = 0;
    std::vector<Property> props;
  };
  std::vector<Element> elements;
  while (std::getline(hs, line)) {
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    if (word == "format") {
      ls >> format;
    } else if (word == "element") {
      Element e;
      ls >> e.name >> e.count;
      elements.push_back(e);
    } else if (word == "property") {
      if (elements.empty()) throw InputError(path, "header", "property before element");
      Property p;
      ls >> p.type;
      if (p.type == "list") ls >> p.countType >> p.type;
      ls >> p.name;
      if (typeSize(p.type) == 0 || (!p.countType.empty() && typeSize(p.countType) == 0))
        throw InputError(path, "header", "unknown property type in '" + line + "'");
      elements.back().props.push_back(p);
    }
  }
  const bool binary = format == "binary_little_endian";
  if (!binary && format != "ascii")
    throw UnsupportedError(path, "header.format", "only ascii and binary_little_endian PLY");

  PlyMesh m;
  size_t off = end + std::strlen("end_header\n");
  std::istringstream as(binary ? std::string() : text.substr(off));
  auto next = [&](const std::string& type, const std::string& elem) -> double {
    if (binary) {
      size_t n = typeSize(type);
      if (off + n > bytes.size()) throw InputError(path, elem, "file ends early");
      double v = readBinary(bytes.data() + off, type);
      off += n;
      return v;
    }
    double v;
    if (!(as >> v)) throw InputError(path, elem, "file ends early");
    return v;
  };
  for (const Element& e : elements) {
    for (size_t i = 0; i < e.count; ++i) {
      double xyz[3] = {0, 0, 0};
      int rgb[3] = {0, 0, 0};
      bool hasRgb = false, hasBone = false;
      int bone = -1;
      for (const Property& p : e.props) {
        if (!p.countType.empty()) {
          int n = static_cast<int>(next(p.countType, e.name));
          std::vector<int> idx(n > 0 ? n : 0);
          for (int k = 0; k < n; ++k) idx[k] = static_cast<int>(next(p.type, e.name));
          if (e.name == "face" && (p.name == "vertex_indices" || p.name == "vertex_index"))
            for (int k = 1; k + 1 < n; ++k) m.triangles.push_back({idx[0], idx[k], idx[k + 1]});
          continue;
        }
        double v = next(p.type, e.name);
        if (p.name == "x") xyz[0] = v;
        else if (p.name == "y") xyz[1] = v;
        else if (p.name == "z") xyz[2] = v;
        else if (p.name == "red") rgb[0] = int(v), hasRgb = true;
        else if (p.name == "green") rgb[1] = int(v);
        else if (p.name == "blue") rgb[2] = int(v);
        else if (p.name == "bone") bone = int(v), hasBone = true;
      }
      if (e.name == "vertex") {
        Vec3 p{xyz[0], xyz[1], xyz[2]};
        if (!isFinite(p))
          throw InputError(path, "vertex[" + std::to_string(i) + "]", "non-finite position");
        m.positions.push_back(p);
        if (hasRgb)
          m.colors.push_back({static_cast<unsigned char>(rgb[0]), static_cast<unsigned char>(rgb[1]),
                              static_cast<unsigned char>(rgb[2])});
        if (hasBone) m.labels.push_back(bone);
      }
    }
  }
  for (const auto& t : m.triangles)
    for (int v : t)
      if (v < 0 || v >= static_cast<int>(m.positions.size()))
        throw InputError(path, "face", "vertex index " + std::to_string(v) + " out of range");
  return m;
}

}  // namespace charmix
