// Union fidelity of the part fields on every shared character, and with holes punched in.
#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <map>
#include <queue>
#include <set>
#include <tuple>

#include "io/character_reader.h"
#include "segment/segment.h"
#include "testkit/pair_fixture.h"
#include "testkit/temp_dir.h"
#include "voxelize/triangle_bvh.h"
#include "voxelize/voxelize.h"
#include "voxelize_fixture.h"

namespace charmix {
namespace {

struct Case {
  const char* folder;
  const char* file;
  bool closed;  // single closed shells (MANIFEST "watertight-ish: yes")
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.folder; }

const Case kCases[] = {
    {"cesium_man", "CesiumMan.glb", true},
    {"fox", "Fox.glb", true},
    {"kaykit_animated_character", "KayKit_AnimatedCharacter_v1.2.glb", false},
    {"kaykit_knight", "Knight.glb", false},
    {"kaykit_mannequin_medium", "Rig_Medium_MovementBasic.glb", false},
    {"luanti_spider", "gltf_spider_animated.gltf", true},
    {"quaternius_cow", "Cow.gltf", true},
    {"quaternius_horse", "Horse.gltf", true},
    {"quaternius_knight", "KnightCharacter.gltf", true},
    {"quaternius_llama", "Llama.gltf", true},
    {"robot_expressive", "RobotExpressive.glb", false},
};

/// Connected components of {union < 0} sampled at voxel centres of a world grid with the
/// parts' voxel size (26-connectivity); each part is evaluated only inside its own box.
struct Components {
  int major = 0;    ///< components of more than one voxel
  int islands = 0;  ///< single negative voxels: features thinner than a voxel
};

Components solidComponents(const PartFieldSet& set, const RigFile& rig) {
  const double cell = set.info().voxelSize;
  Vec3 lo = rig.bounds.min - Vec3{2, 2, 2} * cell, e = rig.bounds.extents() + Vec3{4, 4, 4} * cell;
  int d[3];
  for (int a = 0; a < 3; ++a) d[a] = static_cast<int>(std::ceil(e[a] / cell)) + 1;
  auto at = [&](int i, int j, int k) { return (size_t(i) * d[1] + j) * d[2] + k; };
  std::vector<float> u(size_t(d[0]) * d[1] * d[2], 1e30f);
  for (int p = 0; p < static_cast<int>(set.parts().size()); ++p) {
    const PartFieldSet::Part& part = set.parts()[p];
    Box wb;  // world box of the part's stored region
    for (int c = 0; c < 8; ++c) {
      Vec3 l{c & 1 ? part.activeLocal.max.x : part.activeLocal.min.x,
             c & 2 ? part.activeLocal.max.y : part.activeLocal.min.y,
             c & 4 ? part.activeLocal.max.z : part.activeLocal.min.z};
      wb.extend(part.head + part.frame * l);
    }
    int a0[3], a1[3];
    for (int a = 0; a < 3; ++a) {
      a0[a] = std::max(0, static_cast<int>(std::floor((wb.min[a] - lo[a]) / cell)));
      a1[a] = std::min(d[a] - 1, static_cast<int>(std::ceil((wb.max[a] - lo[a]) / cell)));
    }
    for (int i = a0[0]; i <= a1[0]; ++i)
      for (int j = a0[1]; j <= a1[1]; ++j)
        for (int k = a0[2]; k <= a1[2]; ++k) {
          float& x = u[at(i, j, k)];
          x = std::min(x, static_cast<float>(set.sampleWorld(p, lo + Vec3{double(i), double(j), double(k)} * cell)));
        }
  }
  Components comps;
  std::vector<int8_t> seen(u.size(), 0);
  for (size_t s = 0; s < u.size(); ++s) {
    if (!(u[s] < 0) || seen[s]) continue;
    int size = 0;
    std::queue<size_t> q;
    q.push(s);
    seen[s] = 1;
    while (!q.empty()) {
      size_t c = q.front();
      q.pop();
      ++size;
      int i = int(c / (size_t(d[1]) * d[2])), j = int(c / d[2] % d[1]), k = int(c % d[2]);
      for (int di = -1; di <= 1; ++di)
        for (int dj = -1; dj <= 1; ++dj)
          for (int dk = -1; dk <= 1; ++dk) {
            int a = i + di, b = j + dj, cc = k + dk;
            if (a < 0 || b < 0 || cc < 0 || a >= d[0] || b >= d[1] || cc >= d[2]) continue;
            size_t x = at(a, b, cc);
            if (u[x] < 0 && !seen[x]) seen[x] = 1, q.push(x);
          }
    }
    (size > 1 ? comps.major : comps.islands) += 1;
  }
  return comps;
}

/// Rest vertices on the character's outer surface: those not buried inside another shell
/// (the whole mesh's winding number there is about 1/2, not 3/2).
std::vector<Vec3> surfaceVertices(const PlyMesh& m) {
  TriangleBvh all(m.positions, m.triangles);
  std::vector<Vec3> out;
  for (const Vec3& v : m.positions)
    if (all.windingNumber(v) < 1.0) out.push_back(v);
  return out;
}

/// Shells of the rest mesh: connected components after welding by position.
int meshShells(const PlyMesh& m) {
  std::vector<int> parent(m.positions.size());
  for (size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<int>(i);
  std::function<int(int)> root = [&](int x) { return parent[x] == x ? x : parent[x] = root(parent[x]); };
  std::map<std::tuple<long, long, long>, int> weld;
  Box b;
  for (auto& p : m.positions) b.extend(p);
  double tol = 1e-6 * length(b.extents());
  for (size_t i = 0; i < m.positions.size(); ++i) {
    auto key = std::make_tuple(std::lround(m.positions[i].x / tol), std::lround(m.positions[i].y / tol),
                               std::lround(m.positions[i].z / tol));
    auto [it, fresh] = weld.try_emplace(key, static_cast<int>(i));
    if (!fresh) parent[root(static_cast<int>(i))] = root(it->second);
  }
  for (auto& t : m.triangles) {
    parent[root(t[1])] = root(t[0]);
    parent[root(t[2])] = root(t[0]);
  }
  std::set<int> roots;
  for (auto& t : m.triangles) roots.insert(root(t[0]));
  return static_cast<int>(roots.size());
}

class VoxelizeReal : public ::testing::TestWithParam<Case> {};

TEST_P(VoxelizeReal, UnionOfPartsMatchesRestMesh) {
  const Case& c = GetParam();
  testing::TempDir dir;
  testing::Voxelized v = testing::segmentAndVoxelize(
      std::string(CHARMIX_TEST_DATA) + "/characters/" + c.folder + "/" + c.file, dir.path());
  const SegmentResult& sr = v.segment;
  const VoxelizeResult& vr = v.voxelize;
  PartFieldSet set = PartFieldSet::read(v.parts);
  RigFile rig = readRigJson(sr.rigPath);
  PlyMesh mesh = readPly(sr.meshPath);

  std::vector<Vec3> outer = surfaceVertices(mesh);
  std::vector<double> err = testing::vertexErrors(set, outer);
  double p95 = testing::percentile(err, 0.95), p50 = testing::percentile(err, 0.5);
  std::printf("[ fidelity ] %-26s p50 %.3f p95 %.3f max %.3f voxels over %zu of %zu vertices "
              "(rest buried in other shells); %d grids, %.2f s\n",
              c.folder, p50, p95, testing::percentile(err, 1.0), outer.size(),
              mesh.positions.size(), vr.grids, vr.seconds);
  if (c.closed) EXPECT_LE(p95, 1.0) << c.folder;
  else EXPECT_LE(p95, 1.5) << c.folder << " (open multi-shell mesh: figure reported above)";

  int shells = meshShells(mesh);
  Components comps = solidComponents(set, rig);
  std::printf("[ shells   ] %-26s input shells %d, union components %d (+%d single-voxel islands "
              "at under-resolved tips)\n", c.folder, shells, comps.major, comps.islands);
  EXPECT_LE(comps.major, shells);
  EXPECT_GE(comps.major, 1);
  EXPECT_LE(comps.islands, 2);

  // Far outside every part: positive.
  Vec3 far = rig.bounds.max + rig.bounds.extents() * 2.0;
  for (int i = 0; i < static_cast<int>(set.parts().size()); ++i) EXPECT_GT(set.sampleWorld(i, far), 0);
}

// Holes several voxels wide punched into a closed character: the sign must not leak.
TEST(VoxelizeHoles, PunchedFoxStaysSolid) {
  testing::TempDir dir;
  SegmentSettings seg;
  seg.input = std::string(CHARMIX_TEST_DATA) + "/characters/fox/Fox.glb";
  seg.outputDir = dir.path();
  seg.preview = false;
  SegmentResult sr = runSegment(seg);
  RigFile rig = readRigJson(sr.rigPath);
  PlyMesh mesh = readPly(sr.meshPath);
  const double h = std::max({rig.bounds.extents().x, rig.bounds.extents().y, rig.bounds.extents().z}) / 128;
  // Remove every triangle within 4 voxels of six surface points spread over the body.
  std::vector<Vec3> centres;
  for (int i = 0; i < 6; ++i) centres.push_back(mesh.positions[(i * 2654435761u) % mesh.positions.size()]);
  std::vector<std::array<int, 3>> kept;
  for (const auto& t : mesh.triangles) {
    Vec3 c = (mesh.positions[t[0]] + mesh.positions[t[1]] + mesh.positions[t[2]]) / 3.0;
    bool hole = false;
    for (const Vec3& o : centres) hole = hole || length(c - o) < 4 * h;
    if (!hole) kept.push_back(t);
  }
  const size_t removed = mesh.triangles.size() - kept.size();
  ASSERT_GE(removed, 12u);
  mesh.triangles = kept;
  writePly(sr.meshPath, mesh, "fox with holes");

  VoxelizeSettings vs;
  vs.rigPath = sr.rigPath;
  vs.outputPath = dir.file("parts.vdb");
  VoxelizeResult vr = runVoxelize(vs);
  EXPECT_GE(vr.cappedLoops, 6);
  PartFieldSet set = PartFieldSet::read(vs.outputPath);
  std::vector<Vec3> onSurface;
  std::vector<char> used(mesh.positions.size(), 0);
  for (const auto& t : mesh.triangles)
    for (int v : t) used[v] = 1;
  for (size_t v = 0; v < used.size(); ++v)
    if (used[v]) onSurface.push_back(mesh.positions[v]);
  double p95 = testing::percentile(testing::vertexErrors(set, onSurface), 0.95);
  std::printf("[ holes    ] fox with %zu triangles removed at 6 places: p95 %.3f voxels\n", removed, p95);
  EXPECT_LE(p95, 1.0);
  // The middle of the body and of the head stay inside.
  for (const char* b : {"b_Spine01_02", "b_Spine02_03", "b_Head_05"}) {
    const Bone& bone = rig.skeleton.bones[rig.skeleton.find(b)];
    EXPECT_LT(testing::unionAt(set, (bone.head + bone.tail) * 0.5), 0) << b;
  }
  Components comps = solidComponents(set, rig);
  EXPECT_EQ(comps.major, 1);
}

INSTANTIATE_TEST_SUITE_P(SharedAssets, VoxelizeReal, ::testing::ValuesIn(kCases),
                         [](const auto& i) { return std::string(i.param.folder); });

}  // namespace
}  // namespace charmix
