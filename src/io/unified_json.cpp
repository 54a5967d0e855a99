#include "io/unified_json.h"

#include "core/errors.h"
#include "core/version.h"
#include "io/file_bytes.h"
#include "io/json_fields.h"

namespace charmix {

using ojson = nlohmann::ordered_json;

namespace {
ojson vec(Vec3 v) { return ojson::array({v.x, v.y, v.z}); }
ojson box(const Box& b) {
  if (b.empty()) return nullptr;
  return ojson{{"min", vec(b.min)}, {"max", vec(b.max)}};
}
ojson ref(const BoneRef& r, const std::vector<std::string>& names) {
  if (r.empty()) return nullptr;
  ojson j{{"bone", names.at(r.bone)}};
  if (r.from > 0 || r.to < 1) {
    j["from"] = r.from;
    j["to"] = r.to;
  }
  return j;
}
Box readBox(const JsonField& f) {
  Box b;
  if (f.json().is_null()) return b;
  b.min = f["min"].vec3();
  b.max = f["max"].vec3();
  return b;
}
BoneRef readRef(const JsonField& f, const std::vector<std::string>& names) {
  BoneRef r;
  if (f.json().is_null()) return r;
  std::string n = f["bone"].string();
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == n) r.bone = static_cast<int>(i);
  if (r.bone < 0) f["bone"].fail("unknown bone \"" + n + "\"");
  if (f.has("from")) r.from = f["from"].number(0, 1);
  if (f.has("to")) r.to = f["to"].number(0, 1);
  if (r.from >= r.to) f.fail("from must be below to");
  return r;
}
}  // namespace

void writeUnifiedJson(const std::string& path, const UnifiedFile& u) {
  ojson j;
  j["format"] = kUnifiedFormat;
  j["charmix_version"] = kVersion;
  j["t"] = u.skeleton.t;
  j["source"] = {{"name", u.sourceName}, {"rig", pathForFile(u.sourceRig, path)}, {"bones", u.sourceBones}};
  j["target"] = {{"name", u.targetName}, {"rig", pathForFile(u.targetRig, path)}, {"bones", u.targetBones}};
  j["correspondence"] = pathForFile(u.correspondence, path);
  ojson bones = ojson::array();
  for (const UnifiedBone& k : u.skeleton.bones) {
    ojson b;
    b["name"] = k.name;
    b["parent"] = k.parent >= 0 ? ojson(u.skeleton.bones[k.parent].name) : ojson(nullptr);
    b["type"] = unifiedTypeName(k.type);
    b["source"] = ref(k.source, u.sourceBones);
    b["target"] = ref(k.target, u.targetBones);
    b["head"] = vec(k.head);
    b["tail"] = vec(k.tail);
    b["length"] = k.length;
    b["frame"] = {{"x", vec(k.frame.col(0))}, {"y", vec(k.frame.col(1))}, {"z", vec(k.frame.col(2))}};
    b["box"] = box(k.box);
    b["source_box"] = box(k.sourceBox);
    b["target_box"] = box(k.targetBox);
    bones.push_back(b);
  }
  j["bones"] = bones;
  writeFileAtomic(path, dumpReadable(j));
}

UnifiedFile readUnifiedJson(const std::string& path) {
  std::vector<unsigned char> bytes = readFileBytes(path);
  nlohmann::json doc = JsonField::parse(std::string(bytes.begin(), bytes.end()), path);
  JsonField root(doc, path, "");
  root["format"].expectString(kUnifiedFormat);
  UnifiedFile u;
  u.skeleton.t = root["t"].number(0, 1);
  u.sourceName = root["source"]["name"].string();
  u.sourceRig = resolvePath(root["source"]["rig"].string(), path);
  u.targetName = root["target"]["name"].string();
  u.targetRig = resolvePath(root["target"]["rig"].string(), path);
  for (size_t i = 0; i < root["source"]["bones"].size(); ++i)
    u.sourceBones.push_back(root["source"]["bones"][i].string());
  for (size_t i = 0; i < root["target"]["bones"].size(); ++i)
    u.targetBones.push_back(root["target"]["bones"][i].string());
  u.correspondence = resolvePath(root["correspondence"].string(), path);
  JsonField bones = root["bones"];
  for (size_t i = 0; i < bones.size(); ++i) {
    JsonField b = bones[i];
    UnifiedBone k;
    k.name = b["name"].string();
    if (u.skeleton.find(k.name) >= 0) b["name"].fail("duplicate bone name");
    JsonField parent = b["parent"];
    if (!parent.json().is_null()) {
      k.parent = u.skeleton.find(parent.string());
      if (k.parent < 0) parent.fail("parent is not an earlier bone");
    }
    std::string type = b["type"].string();
    if (type == "constrained") k.type = UnifiedType::Constrained;
    else if (type == "loose") k.type = UnifiedType::Loose;
    else if (type == "virtual") k.type = UnifiedType::Virtual;
    else b["type"].fail("expected constrained, loose or virtual");
    k.source = readRef(b["source"], u.sourceBones);
    k.target = readRef(b["target"], u.targetBones);
    if (k.source.empty() && k.target.empty()) b.fail("references neither character");
    k.head = b["head"].vec3();
    k.tail = b["tail"].vec3();
    k.length = b["length"].number(0, 1e30);
    k.frame = Mat3::fromCols(b["frame"]["x"].vec3(), b["frame"]["y"].vec3(), b["frame"]["z"].vec3());
    k.box = readBox(b["box"]);
    k.sourceBox = readBox(b["source_box"]);
    k.targetBox = readBox(b["target_box"]);
    u.skeleton.bones.push_back(k);
  }
  return u;
}

}  // namespace charmix
