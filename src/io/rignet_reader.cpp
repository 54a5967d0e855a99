#include "io/rignet_reader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <sstream>

#include "core/errors.h"
#include "core/sha256.h"
#include "io/file_bytes.h"

namespace charmix {

std::string rignetRigPath(const std::string& objPath) {
  std::filesystem::path p(objPath);
  return (p.parent_path() / (p.stem().string() + "_rig.txt")).string();
}

Character readRignetCharacter(const std::string& objPath) {
  const std::string rigPath = rignetRigPath(objPath);
  std::vector<unsigned char> objBytes = readFileBytes(objPath);
  std::vector<unsigned char> rigBytes = readFileBytes(rigPath);
  if (objBytes.empty()) throw InputError(objPath, "", "file is empty");
  if (rigBytes.empty()) throw InputError(rigPath, "", "file is empty");

  Character ch;
  ch.name = std::filesystem::path(objPath).stem().string();
  ch.source.file = objPath;
  ch.source.format = "rignet";
  ch.source.sideFiles = {std::filesystem::path(rigPath).filename().string()};
  Sha256 h;
  h.update(objBytes.data(), objBytes.size());
  h.update(rigBytes.data(), rigBytes.size());
  ch.source.sha256 = h.hexDigest();

  // --- mesh
  RestMesh& mesh = ch.mesh;
  {
    std::istringstream in(std::string(objBytes.begin(), objBytes.end()));
    std::string line;
    int lineNo = 0;
    while (std::getline(in, line)) {
      ++lineNo;
      std::istringstream ls(line);
      std::string tag;
      ls >> tag;
      std::string where = "line " + std::to_string(lineNo);
      if (tag == "v") {
        Vec3 p;
        if (!(ls >> p.x >> p.y >> p.z)) throw InputError(objPath, where, "bad vertex");
        if (!isFinite(p)) throw InputError(objPath, where, "non-finite vertex");
        mesh.positions.push_back(p);
      } else if (tag == "f") {
        std::vector<int> idx;
        std::string tok;
        while (ls >> tok) {
          int v = 0;
          try {
            v = std::stoi(tok.substr(0, tok.find('/')));
          } catch (...) {
            throw InputError(objPath, where, "bad face index '" + tok + "'");
          }
          int n = static_cast<int>(mesh.positions.size());
          v = v < 0 ? n + v : v - 1;
          if (v < 0 || v >= n) throw InputError(objPath, where, "face index out of range");
          idx.push_back(v);
        }
        for (size_t k = 1; k + 1 < idx.size(); ++k)
          if (idx[0] != idx[k] && idx[k] != idx[k + 1] && idx[0] != idx[k + 1])
            mesh.triangles.push_back({idx[0], idx[k], idx[k + 1]});
      }
    }
  }
  if (mesh.positions.empty()) throw InputError(objPath, "", "no vertices");

  // --- rig
  std::map<std::string, Vec3> jointPos;
  std::vector<std::string> jointOrder;
  std::map<std::string, std::string> parentOf;
  std::string rootName;
  std::vector<std::vector<std::pair<std::string, double>>> skin(mesh.positions.size());
  {
    std::istringstream in(std::string(rigBytes.begin(), rigBytes.end()));
    std::string line;
    int lineNo = 0;
    while (std::getline(in, line)) {
      ++lineNo;
      std::istringstream ls(line);
      std::string tag;
      if (!(ls >> tag)) continue;
      std::string where = "line " + std::to_string(lineNo);
      if (tag == "joints") {
        std::string name;
        Vec3 p;
        if (!(ls >> name >> p.x >> p.y >> p.z)) throw InputError(rigPath, where, "bad joints line");
        if (!isFinite(p)) throw InputError(rigPath, where, "non-finite joint position");
        if (jointPos.count(name)) throw InputError(rigPath, where, "joint '" + name + "' twice");
        jointPos[name] = p;
        jointOrder.push_back(name);
      } else if (tag == "root") {
        ls >> rootName;
      } else if (tag == "hier") {
        std::string p, c;
        if (!(ls >> p >> c)) throw InputError(rigPath, where, "bad hier line");
        if (parentOf.count(c)) throw InputError(rigPath, where, "joint '" + c + "' has two parents");
        parentOf[c] = p;
      } else if (tag == "skin") {
        long v;
        if (!(ls >> v)) throw InputError(rigPath, where, "bad skin line");
        if (v < 0 || v >= static_cast<long>(skin.size()))
          throw InputError(rigPath, where, "vertex " + std::to_string(v) + " out of range");
        std::string j;
        double w;
        while (ls >> j >> w) {
          if (!std::isfinite(w) || w < 0) throw InputError(rigPath, where, "bad weight");
          skin[v].push_back({j, w});
        }
      } else {
        throw InputError(rigPath, where, "unknown record '" + tag + "'");
      }
    }
  }
  if (jointOrder.empty()) throw InputError(rigPath, "joints", "no joints");
  for (auto& [c, p] : parentOf) {
    if (!jointPos.count(c)) throw InputError(rigPath, "hier", "unknown joint '" + c + "'");
    if (!jointPos.count(p)) throw InputError(rigPath, "hier", "unknown joint '" + p + "'");
  }
  for (auto& [c, p0] : parentOf) {  // cycle check
    std::string p = p0;
    for (size_t steps = 0; parentOf.count(p); p = parentOf[p])
      if (++steps > jointOrder.size()) throw InputError(rigPath, "hier", "cycle through '" + c + "'");
  }
  std::map<std::string, std::vector<std::string>> kids;
  for (const std::string& j : jointOrder)
    if (parentOf.count(j)) kids[parentOf[j]].push_back(j);

  Skeleton& sk = ch.skeleton;
  std::map<std::string, int> index;
  std::function<void(const std::string&, int)> visit = [&](const std::string& j, int parent) {
    Bone b;
    b.name = j;
    b.parent = parent;
    b.head = jointPos[j];
    int me = sk.size();
    index[j] = me;
    if (parent >= 0) sk.bones[parent].children.push_back(me);
    sk.bones.push_back(b);
    for (const std::string& c : kids[j]) visit(c, me);
  };
  if (!rootName.empty()) {
    if (!jointPos.count(rootName)) throw InputError(rigPath, "root", "unknown joint '" + rootName + "'");
    if (parentOf.count(rootName)) throw InputError(rigPath, "root", "root has a parent");
    visit(rootName, -1);
  }
  for (const std::string& j : jointOrder)
    if (!parentOf.count(j) && j != rootName) visit(j, -1);

  for (size_t v = 0; v < skin.size(); ++v) {
    std::vector<std::pair<int, double>> acc;
    for (auto& [j, w] : skin[v]) {
      auto it = index.find(j);
      if (it == index.end()) throw InputError(rigPath, "skin", "unknown joint '" + j + "'");
      if (w > 0) acc.push_back({it->second, w});
    }
    if (acc.empty()) throw InputError(rigPath, "skin", "vertex " + std::to_string(v) + " has no weight");
    std::sort(acc.begin(), acc.end(), [](auto& a, auto& b) {
      return a.second != b.second ? a.second > b.second : a.first < b.first;
    });
    SkinInfluences inf;
    int n = std::min<int>(kMaxInfluences, static_cast<int>(acc.size()));
    double sum = 0;
    for (int i = 0; i < n; ++i) sum += acc[i].second;
    for (int i = 0; i < n; ++i) {
      inf.bone[i] = acc[i].first;
      inf.weight[i] = static_cast<float>(acc[i].second / sum);
      inf.rest[i] = mesh.positions[v];
    }
    mesh.influences.push_back(inf);
  }
  return ch;
}

}  // namespace charmix
