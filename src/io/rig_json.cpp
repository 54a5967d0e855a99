#include "io/rig_json.h"

#include <filesystem>

#include "core/errors.h"
#include "core/rig_builder.h"
#include "core/version.h"
#include "io/file_bytes.h"
#include "io/json_fields.h"

namespace charmix {

using nlohmann::json;

RigFile makeRigFile(const Character& ch, const std::string& meshFile) {
  RigFile r;
  r.name = ch.name;
  r.source = ch.source;
  r.skeleton = ch.skeleton;
  r.labels = ch.mesh.labels;
  r.meshFile = meshFile;
  r.meshVertices = static_cast<int>(ch.mesh.positions.size());
  r.meshTriangles = static_cast<int>(ch.mesh.triangles.size());
  r.height = restHeight(ch.mesh);
  for (const Vec3& p : ch.mesh.positions) r.bounds.extend(p);
  for (const Clip& c : ch.clips)
    r.clips.push_back({c.index, c.name, c.start, c.duration, static_cast<int>(c.channels.size())});
  r.skins = ch.skins;
  r.rigidMeshes = ch.rigidMeshes;
  return r;
}

void writeRigJson(const std::string& path, const RigFile& r) {
  // Ordered, so "format" comes first where tools (and replace checks) look for it.
  using ojson = nlohmann::ordered_json;
  auto vec = [](Vec3 v) { return ojson::array({v.x, v.y, v.z}); };
  ojson j;
  j["format"] = kRigFormat;
  j["charmix_version"] = kVersion;
  j["name"] = r.name;
  j["source"] = {{"file", pathForFile(r.source.file, path)},
                 {"format", r.source.format},
                 {"sha256", r.source.sha256},
                 {"side_files", r.source.sideFiles}};
  j["rest"] = {{"height", r.height},
               {"bounds", {{"min", vec(r.bounds.min)}, {"max", vec(r.bounds.max)}}},
               {"up", "+Y"}};
  j["mesh"] = {{"file", r.meshFile},
               {"vertices", r.meshVertices},
               {"triangles", r.meshTriangles},
               {"skins", r.skins},
               {"rigid_meshes", r.rigidMeshes},
               {"colours", r.meshColours}};
  ojson bones = ojson::array();
  for (const Bone& b : r.skeleton.bones) {
    ojson jb;
    jb["name"] = b.name;
    jb["parent"] = b.parent >= 0 ? ojson(r.skeleton.bones[b.parent].name) : ojson(nullptr);
    jb["node"] = b.node;
    jb["level"] = b.level;
    jb["head"] = vec(b.head);
    jb["tail"] = vec(b.tail);
    jb["length"] = b.length;
    jb["frame"] = {{"x", vec(b.frame.col(0))},
                   {"y", vec(b.frame.col(1))},
                   {"z", vec(b.frame.col(2))}};
    if (b.part.empty())
      jb["part"] = {{"vertices", 0}, {"min", nullptr}, {"max", nullptr}};
    else
      jb["part"] = {{"vertices", b.partVertices},
                    {"min", vec(b.part.min)},
                    {"max", vec(b.part.max)}};
    bones.push_back(jb);
  }
  j["bones"] = bones;
  ojson clips = ojson::array();
  for (const ClipInfo& c : r.clips)
    clips.push_back({{"index", c.index},
                     {"name", c.name},
                     {"start", c.start},
                     {"duration", c.duration},
                     {"channels", c.channels}});
  j["clips"] = clips;
  j["labels"] = r.labels;  // last: thousands of numbers on one line
  std::string text = dumpReadable(j);
  writeFileAtomic(path, text);
}

RigFile readRigJson(const std::string& path) {
  std::vector<unsigned char> bytes = readFileBytes(path);
  json doc = JsonField::parse(std::string(bytes.begin(), bytes.end()), path);
  JsonField root(doc, path, "");
  root["format"].expectString(kRigFormat);
  RigFile r;
  r.name = root["name"].string();
  JsonField src = root["source"];
  r.source.file = resolvePath(src["file"].string(), path);
  r.source.format = src["format"].string();
  r.source.sha256 = src["sha256"].string();
  r.height = root["rest"]["height"].number(0, 1e30);
  r.bounds.min = root["rest"]["bounds"]["min"].vec3();
  r.bounds.max = root["rest"]["bounds"]["max"].vec3();
  JsonField mesh = root["mesh"];
  r.meshFile = mesh["file"].string();
  r.meshVertices = mesh["vertices"].integer(0, INT32_MAX);
  r.meshTriangles = mesh["triangles"].integer(0, INT32_MAX);
  if (mesh.has("skins")) r.skins = mesh["skins"].integer(0, INT32_MAX);
  if (mesh.has("rigid_meshes")) r.rigidMeshes = mesh["rigid_meshes"].integer(0, INT32_MAX);
  if (mesh.has("colours")) {
    r.meshColours = mesh["colours"].string();
    if (r.meshColours != "base" && r.meshColours != "parts")
      mesh["colours"].fail("expected \"base\" or \"parts\"");
  }

  JsonField bones = root["bones"];
  const size_t nb = bones.size();
  if (nb == 0) bones.fail("no bones");
  Skeleton& sk = r.skeleton;
  for (size_t i = 0; i < nb; ++i) {
    JsonField jb = bones[i];
    Bone b;
    b.name = jb["name"].string();
    if (b.name.empty()) jb["name"].fail("empty bone name");
    if (sk.find(b.name) >= 0) jb["name"].fail("duplicate bone name \"" + b.name + "\"");
    JsonField parent = jb["parent"];
    if (!parent.json().is_null()) {
      std::string pn = parent.string();
      b.parent = sk.find(pn);
      if (b.parent < 0) parent.fail("parent \"" + pn + "\" is not an earlier bone");
      sk.bones[b.parent].children.push_back(static_cast<int>(i));
    }
    b.node = jb["node"].integer(-1, INT32_MAX);
    b.level = jb["level"].integer(0, 1 << 20);
    b.head = jb["head"].vec3();
    b.tail = jb["tail"].vec3();
    b.length = jb["length"].number(0, 1e30);
    JsonField fr = jb["frame"];
    b.frame = Mat3::fromCols(fr["x"].vec3(), fr["y"].vec3(), fr["z"].vec3());
    if (std::abs(determinant(b.frame) - 1) > 1e-4) fr.fail("not a right-handed orthonormal frame");
    JsonField part = jb["part"];
    b.partVertices = part["vertices"].integer(0, INT32_MAX);
    if (b.partVertices > 0) {
      b.part.min = part["min"].vec3();
      b.part.max = part["max"].vec3();
      if (b.part.empty()) part.fail("min exceeds max");
    }
    sk.bones.push_back(std::move(b));
  }
  JsonField clips = root["clips"];
  for (size_t i = 0; i < clips.size(); ++i) {
    JsonField c = clips[i];
    r.clips.push_back({c["index"].integer(0, INT32_MAX), c["name"].string(),
                       c["start"].number(), c["duration"].number(0, 1e9),
                       c["channels"].integer(0, INT32_MAX)});
  }
  JsonField labels = root["labels"];
  if (labels.size() != static_cast<size_t>(r.meshVertices))
    labels.fail("has " + std::to_string(labels.size()) + " entries for " +
                std::to_string(r.meshVertices) + " vertices");
  r.labels.resize(labels.size());
  for (size_t i = 0; i < labels.size(); ++i)
    r.labels[i] = labels[i].integer(-1, static_cast<int>(nb) - 1);
  return r;
}

std::string rigMeshPath(const std::string& rigPath, const RigFile& rig) {
  std::filesystem::path p(rig.meshFile);
  if (p.is_absolute()) return p.string();
  return (std::filesystem::path(rigPath).parent_path() / p).string();
}

}  // namespace charmix
