// The blend's vertex colours against the characters' own base colour: at t = 0 (1) each
// PLY vertex should carry the source's (target's) base colour at the nearest point of the
// source (target) surface, rest and posed; in between, each channel should lie between
// the two sides' colours at the vertex's box-mapped points.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <tuple>

#include "blend/blend.h"
#include "core/base_colour.h"
#include "core/pose.h"
#include "core/texture.h"
#include "io/character_reader.h"
#include "io/ply.h"
#include "io/pose_json.h"
#include "io/rig_json.h"
#include "pose/pose_stage.h"
#include "render/level_set_mesh.h"
#include "testkit/pair_fixture.h"
#include "unify/unify.h"
#include "voxelize/triangle_bvh.h"
#include "voxelize/voxelize.h"

namespace charmix {
namespace {

constexpr double kTolerance = 0.05;  // per channel, sRGB in [0, 1]

/// A character's surface (rest, or skinned by a pose) and its base colour anywhere on it.
struct Reference {
  Character character;
  std::vector<Vec3> positions;
  std::unique_ptr<TriangleBvh> bvh;
  Reference(const std::string& rigPath, const std::vector<Mat4>* posed) {
    const RigFile rig = readRigJson(rigPath);
    character = loadCharacter(rig.source.file, true);
    positions = posed ? skinMesh(character, *posed) : character.mesh.positions;
    bvh = std::make_unique<TriangleBvh>(positions, character.mesh.triangles);
  }
  /// sRGB base colour of the surface point nearest `x`.
  Vec3 at(Vec3 x) const {
    int tri = -1;
    bvh->distance(x, &tri);
    const auto& t = character.mesh.triangles[tri];
    const Vec3 w = closestBarycentric(x, positions[t[0]], positions[t[1]], positions[t[2]]);
    const Vec3 c = surfaceBaseColour(character, t, w);
    return {linearToSrgb(c.x), linearToSrgb(c.y), linearToSrgb(c.z)};
  }
};

Vec3 plyColour(const PlyMesh& m, size_t v) {
  return {m.colors[v][0] / 255.0, m.colors[v][1] / 255.0, m.colors[v][2] / 255.0};
}

bool within(Vec3 a, Vec3 b) {
  for (int c = 0; c < 3; ++c)
    if (std::abs(a[c] - b[c]) > kTolerance) return false;
  return true;
}

struct Pair {
  std::unique_ptr<testing::SegmentedPair> p;
  Pair(const std::string& source, const std::string& target) : p(testing::makeSegmentedPair(source, target)) {
    for (const std::string& rig : {p->sourceRig, p->targetRig}) {
      VoxelizeSettings v;
      v.rigPath = rig;
      v.outputPath = (std::filesystem::path(rig).parent_path() / "parts.vdb").string();
      runVoxelize(v);
    }
  }
  /// Blends at t, rest pose (clip empty) or the clip at `frame`; the pose read back.
  PlyMesh blend(double t, const std::string& clip, int frame, PoseFile* pose,
                std::unique_ptr<BlendField>* field = nullptr, std::string* vdb = nullptr) {
    const std::string tag = std::to_string(t) + clip.substr(0, clip.find(':')) + std::to_string(frame);
    UnifySettings us;
    us.correspondencePath = p->correspondence;
    us.t = t;
    us.outputPath = p->dir.file("u" + tag + ".json");
    us.force = true;
    runUnify(us);
    PoseSettings ps;
    ps.unifiedPath = us.outputPath;
    ps.clip = clip;
    ps.frame = frame;
    ps.outputPath = p->dir.file("p" + tag + ".json");
    ps.force = true;
    runPose(ps);
    *pose = readPoseJson(ps.outputPath);
    BlendSettings bs;
    bs.posePath = ps.outputPath;
    bs.outputPath = p->dir.file("f" + tag + ".vdb");
    bs.meshPath = p->dir.file("f" + tag + ".ply");
    bs.force = true;
    runBlend(bs);
    if (field) *field = std::make_unique<BlendField>(bs);
    if (vdb) *vdb = bs.outputPath;
    return readPly(bs.meshPath);
  }
};

/// Share of the mesh's vertices whose colour is within the tolerance of the reference
/// surface's colour at the nearest point.
double endpointShare(const PlyMesh& m, const Reference& ref) {
  size_t good = 0;
  std::vector<double> bad, ok;
  for (size_t v = 0; v < m.positions.size(); ++v) {
    const bool w = within(plyColour(m, v), ref.at(m.positions[v]));
    good += w;
    (w ? ok : bad).push_back(ref.bvh->distance(m.positions[v]));
  }
  if (std::getenv("CHARMIX_COLOUR_DEBUG")) {
    std::sort(bad.begin(), bad.end());
    std::sort(ok.begin(), ok.end());
    std::printf("  debug: %zu bad, median distance bad %.4g ok %.4g\n", bad.size(), bad.empty() ? 0 : bad[bad.size() / 2], ok.empty() ? 0 : ok[ok.size() / 2]);
  }
  return m.positions.empty() ? 0 : double(good) / m.positions.size();
}

/// A character's rest patches, one per bone: the triangles touching a vertex labelled
/// with it (as voxelize cuts them), for the colour a part's box-mapped point should take.
struct PatchReference {
  const Reference& whole;
  RigFile rig;
  std::map<int, std::vector<std::array<int, 3>>> patches;  // bone -> triangles
  std::map<int, std::unique_ptr<TriangleBvh>> bvhs;
  PatchReference(const Reference& w, const std::string& rigPath) : whole(w), rig(readRigJson(rigPath)) {}
  /// sRGB colour at the point of bone `name`'s patch nearest the bone-local point.
  Vec3 at(const std::string& name, Vec3 local) {
    const int b = rig.skeleton.find(name);
    const Bone& bone = rig.skeleton.bones[b];
    const Vec3 x = bone.head + bone.frame * local;
    if (!bvhs.count(b)) {
      auto& tris = patches[b];
      for (const auto& t : whole.character.mesh.triangles)
        if (rig.labels[t[0]] == b || rig.labels[t[1]] == b || rig.labels[t[2]] == b) tris.push_back(t);
      bvhs[b] = std::make_unique<TriangleBvh>(whole.positions, tris);
    }
    int tri = -1;
    bvhs[b]->distance(x, &tri);
    const auto& t = patches[b][tri];
    const auto& p = whole.positions;
    const Vec3 w = closestBarycentric(x, p[t[0]], p[t[1]], p[t[2]]);
    const Vec3 c = surfaceBaseColour(whole.character, t, w);
    return {linearToSrgb(c.x), linearToSrgb(c.y), linearToSrgb(c.z)};
  }
};

/// Shares of the vertices of an in-between mesh whose every channel lies between the two
/// sides' colours at the vertex's box-mapped points, within the tolerance, found here
/// independently of the blend's own lookup: (first) at the nearest point of each side's
/// part patch, the blend's definition; (second) at the nearest point of each side's whole
/// rest surface, which differs where a mapped point lies nearer another part.
std::pair<double, double> betweenShares(const PlyMesh& m, const BlendField& field, const std::string& sourceRig,
                                        const std::string& targetRig) {
  const Reference src(sourceRig, nullptr), dst(targetRig, nullptr);
  PatchReference ps(src, sourceRig), pd(dst, targetRig);
  auto world = [](const RigFile& r, const std::string& bone, Vec3 local) {
    const Bone& b = r.skeleton.bones[r.skeleton.find(bone)];
    return b.head + b.frame * local;
  };
  auto between = [](Vec3 c, Vec3 a, Vec3 b) {
    for (int k = 0; k < 3; ++k)
      if (c[k] < std::min(a[k], b[k]) - kTolerance || c[k] > std::max(a[k], b[k]) + kTolerance) return false;
    return true;
  };
  size_t patch = 0, whole = 0;
  for (size_t v = 0; v < m.positions.size(); ++v) {
    const BlendField::Mapped mp = field.mapped(m.positions[v]);
    const bool hs = !mp.sourceBone.empty() && mp.weightTarget < 1, hd = !mp.targetBone.empty() && mp.weightTarget > 0;
    Vec3 cs = hs ? ps.at(mp.sourceBone, mp.source) : Vec3{}, cd = hd ? pd.at(mp.targetBone, mp.target) : Vec3{};
    Vec3 ws = hs ? src.at(world(ps.rig, mp.sourceBone, mp.source)) : Vec3{};
    Vec3 wd = hd ? dst.at(world(pd.rig, mp.targetBone, mp.target)) : Vec3{};
    if (!hs) cs = cd, ws = wd;
    if (!hd) cd = cs, wd = ws;
    const Vec3 c = plyColour(m, v);
    patch += between(c, cs, cd);
    whole += between(c, ws, wd);
  }
  const double n = std::max<double>(1, m.positions.size());
  return {patch / n, whole / n};
}

struct Shares {
  double sourceRest = 0, targetRest = 0, sourcePosed = 0, targetPosed = 0, between = 0, betweenWhole = 0;
};

/// Posed ends: the source under `sourceClip` at t = 0, the target under `targetClip` at
/// t = 1 (each empty: rest again). Each side's own clip makes the blend's end the
/// character posed exactly; a clip transferred from the other side poses it as the unified
/// skeleton moves, which the skinned reference only approximates.
Shares measure(Pair& pair, const std::string& sourceClip, const std::string& targetClip, int frame) {
  Shares s;
  PoseFile pose;
  s.sourceRest = endpointShare(pair.blend(0, "", 0, &pose), Reference(pair.p->sourceRig, nullptr));
  s.targetRest = endpointShare(pair.blend(1, "", 0, &pose), Reference(pair.p->targetRig, nullptr));
  PlyMesh m = pair.blend(0, sourceClip, sourceClip.empty() ? 0 : frame, &pose);
  s.sourcePosed = endpointShare(m, Reference(pair.p->sourceRig, &pose.source.world));
  m = pair.blend(1, targetClip, targetClip.empty() ? 0 : frame, &pose);
  s.targetPosed = endpointShare(m, Reference(pair.p->targetRig, &pose.target.world));
  std::unique_ptr<BlendField> field;
  m = pair.blend(0.5, "", 0, &pose, &field);
  std::tie(s.between, s.betweenWhole) = betweenShares(m, *field, pair.p->sourceRig, pair.p->targetRig);
  return s;
}

void expectShares(const Shares& s) {
  EXPECT_GE(s.sourceRest, 0.95);
  EXPECT_GE(s.targetRest, 0.95);
  EXPECT_GE(s.sourcePosed, 0.95);
  EXPECT_GE(s.targetPosed, 0.95);
  EXPECT_GE(s.between, 0.95);
}

void print(const char* name, const Shares& s) {
  std::printf("%-64s t=0 rest %.3f posed %.3f | t=1 rest %.3f posed %.3f | t=0.5 between %.3f (whole surface %.3f)\n",
              name, s.sourceRest, s.sourcePosed, s.targetRest, s.targetPosed, s.between, s.betweenWhole);
}

// Textures (the fox's painted one, linear filtering) against vertex colours times a
// nearest-filtered atlas (the blocky cat).
TEST(BlendColour, FoxToCubeCatKeepsEachSidesBaseColour) {
  Pair pair("fox/Fox.glb", "quaternius_cube_cat/Cat.gltf");
  const Shares s = measure(pair, "source:#0", "target:#0", 10);
  print("fox -> quaternius_cube_cat", s);
  expectShares(s);
  // The frame's colour grid, read at the level set's own mesh (as the renderer reads a
  // .vdb), carries the same colours.
  PoseFile pose;
  std::string vdb;
  pair.blend(0, "source:#0", 10, &pose, nullptr, &vdb);
  const RenderMesh fromGrid = meshLevelSet(vdb);
  ASSERT_EQ(fromGrid.colors.size(), fromGrid.positions.size());
  PlyMesh m;
  for (size_t v = 0; v < fromGrid.positions.size(); ++v) {
    const auto& p = fromGrid.positions[v];
    const auto& c = fromGrid.colors[v];
    m.positions.push_back({p[0], p[1], p[2]});
    m.colors.push_back(linearToSrgb8({c[0], c[1], c[2]}));
  }
  const double grid = endpointShare(m, Reference(pair.p->sourceRig, &pose.source.world));
  std::printf("fox posed t=0 from the colour grid: %.3f\n", grid);
  EXPECT_GE(grid, 0.85);  // trilinear over voxels: a texture's edges blur by a voxel
}

// An unlit textured character against flat per-primitive material colours.
TEST(BlendColour, CuteBatToQuaterniusKnightKeepsEachSidesBaseColour) {
  Pair pair("quaternius_cute_bat/Bat.gltf", "quaternius_knight/KnightCharacter.gltf");
  const Shares s = measure(pair, "source:#0", "target:#0", 10);
  print("quaternius_cute_bat -> quaternius_knight", s);
  expectShares(s);
}

// Every bundled character as a source (paired with the next in the list) and as a
// target (of the one before): the numbers of docs/colour.md. Several minutes; run with
// --gtest_also_run_disabled_tests.
TEST(BlendColour, DISABLED_AllCharacters) {
  const std::vector<std::string> all{
      "cesium_man/CesiumMan.glb", "fox/Fox.glb", "kaykit_animated_character/KayKit_AnimatedCharacter_v1.2.glb",
      "kaykit_knight/Knight.glb", "kaykit_mannequin_medium/Rig_Medium_MovementBasic.glb",
      "luanti_spider/gltf_spider_animated.gltf", "quaternius_adventurer_man/Adventurer.gltf",
      "quaternius_cow/Cow.gltf", "quaternius_cube_cat/Cat.gltf", "quaternius_cube_character_male/Character_Male_1.gltf",
      "quaternius_cute_bat/Bat.gltf", "quaternius_horse/Horse.gltf", "quaternius_knight/KnightCharacter.gltf",
      "quaternius_llama/Llama.gltf", "quaternius_mech_george/George.gltf",
      "quaternius_pirate_shark/Characters_Shark.gltf", "quaternius_pirate_skeleton/Characters_Skeleton.gltf",
      "quaternius_wolf/Wolf.gltf", "robot_expressive/RobotExpressive.glb"};
  const char* only = std::getenv("CHARMIX_COLOUR_ONLY");  // one source, for a closer look
  for (size_t i = 0; i < all.size(); ++i) {
    const std::string& a = all[i];
    if (only && a.find(only) != 0) continue;
    const std::string& b = all[(i + 1) % all.size()];
    Pair pair(a, b);
    // Each side's own first clip (rest when it has none).
    const bool sc = !readRigJson(pair.p->sourceRig).clips.empty(), tc = !readRigJson(pair.p->targetRig).clips.empty();
    const Shares s = measure(pair, sc ? "source:#0" : "", tc ? "target:#0" : "", 10);
    print((a.substr(0, a.find('/')) + (sc ? "" : " (rest)") + " -> " + b.substr(0, b.find('/')) + (tc ? "" : " (rest)")).c_str(), s);
    std::fflush(stdout);
  }
}

}  // namespace
}  // namespace charmix
