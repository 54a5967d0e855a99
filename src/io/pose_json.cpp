#include "io/pose_json.h"

#include "core/errors.h"
#include "core/version.h"
#include "io/file_bytes.h"
#include "io/json_fields.h"

namespace charmix {

using ojson = nlohmann::ordered_json;

namespace {

ojson mat(const Mat4& m) {
  ojson a = ojson::array();
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) a.push_back(m.m[c][r]);
  return a;
}

ojson side(const PoseSide& s) {
  ojson bones = ojson::array();
  for (size_t i = 0; i < s.bones.size(); ++i)
    bones.push_back({{"name", s.bones[i]}, {"delta", mat(s.deltas[i])}, {"world", mat(s.world[i])}});
  return bones;
}

Mat4 readMat(const JsonField& f) {
  if (f.size() != 16) f.fail("expected 16 numbers (column-major 4x4)");
  double v[16];
  for (size_t i = 0; i < 16; ++i) v[i] = f[i].number();
  return Mat4::fromColumnMajor(v);
}

PoseSide readSide(const JsonField& f) {
  PoseSide s;
  for (size_t i = 0; i < f.size(); ++i) {
    s.bones.push_back(f[i]["name"].string());
    s.deltas.push_back(readMat(f[i]["delta"]));
    s.world.push_back(readMat(f[i]["world"]));
  }
  return s;
}

}  // namespace

void writePoseJson(const std::string& path, const PoseFile& p) {
  ojson j;
  j["format"] = kPoseFormat;
  j["charmix_version"] = kVersion;
  j["unified"] = pathForFile(p.unified, path);
  j["clip"] = p.clip;
  j["frame"] = p.frame;
  j["fps"] = p.fps;
  j["time"] = p.time;
  j["t"] = p.t;
  j["unified_bones"] = side(p.unifiedSide);
  j["source_bones"] = side(p.source);
  j["target_bones"] = side(p.target);
  writeFileAtomic(path, dumpReadable(j, 400));
}

PoseFile readPoseJson(const std::string& path) {
  std::vector<unsigned char> bytes = readFileBytes(path);
  nlohmann::json doc = JsonField::parse(std::string(bytes.begin(), bytes.end()), path);
  JsonField root(doc, path, "");
  root["format"].expectString(kPoseFormat);
  PoseFile p;
  p.unified = resolvePath(root["unified"].string(), path);
  p.clip = root["clip"].string();
  p.frame = root["frame"].integer();
  p.fps = root["fps"].number(1e-3, 1e4);
  p.time = root["time"].number();
  p.t = root["t"].number(0, 1);
  p.unifiedSide = readSide(root["unified_bones"]);
  p.source = readSide(root["source_bones"]);
  p.target = readSide(root["target_bones"]);
  return p;
}

}  // namespace charmix
