#include "testkit/procedural_mesh.h"

#include <cmath>
#include <filesystem>
#include <map>

#include "core/character.h"
#include "core/rig_builder.h"
#include "io/ply.h"
#include "io/rig_json.h"

namespace charmix::testing {

void icosphere(Vec3 c, double r, int levels, std::vector<Vec3>* pos,
               std::vector<std::array<int, 3>>* tris) {
  const double g = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vec3> p = {{-1, g, 0}, {1, g, 0},  {-1, -g, 0}, {1, -g, 0}, {0, -1, g},  {0, 1, g},
                         {0, -1, -g}, {0, 1, -g}, {g, 0, -1},  {g, 0, 1},  {-g, 0, -1}, {-g, 0, 1}};
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& v : p) v = normalize(v);
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto m = [&](int a, int b) {
      auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      p.push_back(normalize(p[a] + p[b]));
      return mid[key] = static_cast<int>(p.size()) - 1;
    };
    std::vector<std::array<int, 3>> nf;
    for (auto& t : f) {
      int a = m(t[0], t[1]), b = m(t[1], t[2]), cc = m(t[2], t[0]);
      nf.push_back({t[0], a, cc});
      nf.push_back({t[1], b, a});
      nf.push_back({t[2], cc, b});
      nf.push_back({a, b, cc});
    }
    f = nf;
  }
  int base = static_cast<int>(pos->size());
  for (auto& v : p) pos->push_back(c + v * r);
  for (auto& t : f) tris->push_back({base + t[0], base + t[1], base + t[2]});
}

void boxMesh(Vec3 lo, Vec3 hi, std::vector<Vec3>* pos, std::vector<std::array<int, 3>>* tris) {
  int base = static_cast<int>(pos->size());
  for (int c = 0; c < 8; ++c)
    pos->push_back({c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z});
  const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                        {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (auto& t : f) tris->push_back({base + t[0], base + t[1], base + t[2]});
}

void writeRigidCharacter(const std::string& dir, const std::string& name,
                         const std::vector<PartSpec>& parts) {
  Character ch;
  ch.name = name;
  ch.source.file = name;
  ch.source.format = "procedural";
  for (size_t i = 0; i < parts.size(); ++i) {
    Bone b;
    b.name = parts[i].name;
    b.parent = parts[i].parent;
    b.head = parts[i].head;
    if (b.parent >= 0) ch.skeleton.bones[b.parent].children.push_back(static_cast<int>(i));
    ch.skeleton.bones.push_back(b);
    int base = static_cast<int>(ch.mesh.positions.size());
    for (const Vec3& p : parts[i].positions) {
      ch.mesh.positions.push_back(p);
      SkinInfluences inf;
      inf.bone[0] = static_cast<int>(i);
      inf.weight[0] = 1;
      inf.rest[0] = p;
      ch.mesh.influences.push_back(inf);
    }
    for (const auto& t : parts[i].triangles)
      ch.mesh.triangles.push_back({base + t[0], base + t[1], base + t[2]});
  }
  completeRig(ch);
  std::filesystem::create_directories(dir);
  PlyMesh ply;
  ply.positions = ch.mesh.positions;
  ply.triangles = ch.mesh.triangles;
  ply.labels = ch.mesh.labels;
  writePly(dir + "/rest.ply", ply, name);
  writeRigJson(dir + "/rig.json", makeRigFile(ch, "rest.ply"));
}

}  // namespace charmix::testing
