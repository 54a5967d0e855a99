// The blend stage end to end on real characters: endpoint fidelity, orientation, errors.
#include <gtest/gtest.h>

#include <sstream>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <set>

#include "blend/blend.h"
#include "core/pose.h"
#include "eval/surface_distance.h"
#include "eval/surface_measures.h"
#include "io/character_reader.h"
#include "io/correspondence_json.h"
#include "io/ply.h"
#include "io/rig_json.h"
#include "pose/pose_stage.h"
#include "testkit/pair_fixture.h"
#include "unify/unify.h"
#include "voxelize/triangle_bvh.h"
#include "voxelize/voxelize.h"

namespace charmix {
namespace {

/// Voxelizes both characters of the pair beside their rig.json.
void voxelize(const testing::SegmentedPair& p) {
  for (const std::string& rig : {p.sourceRig, p.targetRig}) {
    VoxelizeSettings v;
    v.rigPath = rig;
    v.outputPath = rig.substr(0, rig.size() - std::string("rig.json").size()) + "parts.vdb";
    runVoxelize(v);
  }
}

std::unique_ptr<testing::SegmentedPair> voxelized(std::unique_ptr<testing::SegmentedPair> p) {
  voxelize(*p);
  return p;
}

testing::SegmentedPair& horseCow() {
  static std::unique_ptr<testing::SegmentedPair> p = voxelized(
      testing::makeSegmentedPair("quaternius_horse/Horse.gltf", "quaternius_cow/Cow.gltf"));
  return *p;
}

testing::SegmentedPair& knightMannequin() {
  static std::unique_ptr<testing::SegmentedPair> p = voxelized(testing::makeSegmentedPair(
      "kaykit_knight/Knight.glb", "kaykit_mannequin_medium/Rig_Medium_MovementBasic.glb"));
  return *p;
}

/// Blends the rest pose at t; returns the mesh (and the settings used).
PlyMesh blendRest(testing::SegmentedPair& p, double t, BlendResult* res = nullptr,
                  BlendSettings* used = nullptr, bool keepPockets = false) {
  std::string tag = std::to_string(t);
  UnifySettings us;
  us.correspondencePath = p.correspondence;
  us.t = t;
  us.outputPath = p.dir.file("u" + tag + ".json");
  us.force = true;
  runUnify(us);
  PoseSettings ps;
  ps.unifiedPath = us.outputPath;
  ps.outputPath = p.dir.file("p" + tag + ".json");
  ps.force = true;
  runPose(ps);
  BlendSettings bs;
  bs.posePath = ps.outputPath;
  bs.outputPath = p.dir.file("f" + tag + ".vdb");
  bs.meshPath = p.dir.file("f" + tag + ".ply");
  bs.keepPockets = keepPockets;
  bs.force = true;
  BlendResult r = runBlend(bs);
  if (res) *res = r;
  if (used) *used = bs;
  return readPly(bs.meshPath);
}

/// Outer rest vertices of a rig (not buried inside another shell).
std::vector<Vec3> outerVertices(const std::string& rigPath) {
  RigFile rig = readRigJson(rigPath);
  PlyMesh rest = readPly(rigMeshPath(rigPath, rig));
  TriangleBvh all(rest.positions, rest.triangles);
  std::vector<Vec3> out;
  for (const Vec3& v : rest.positions)
    if (all.windingNumber(v) < 1.0) out.push_back(v);
  return out;
}

double p95(std::vector<double> d) { return quantile(std::move(d), 0.95); }

EvalSurface surface(const PlyMesh& m) {
  EvalSurface s;
  s.positions = m.positions;
  s.triangles = m.triangles;
  return s;
}

double signedVolume(const PlyMesh& m) { return enclosedVolume(surface(m)); }

TEST(Blend, RestEndpointsMatchSourceAndTarget) {
  for (testing::SegmentedPair* p : {&horseCow(), &knightMannequin()}) {
    for (double t : {0.0, 1.0}) {
      BlendResult r;
      BlendSettings bs;
      PlyMesh m = blendRest(*p, t, &r, &bs);
      std::vector<Vec3> verts = outerVertices(t == 0 ? p->sourceRig : p->targetRig);
      // The blended field's zero set (what the paper measures) and the written mesh.
      BlendField field(bs);
      TriangleBvh blended(m.positions, m.triangles);
      std::vector<double> onField, onMesh;
      for (const Vec3& v : verts) {
        onField.push_back(std::abs(field.value(v)) / r.voxelSize);
        onMesh.push_back(blended.distance(v) / r.voxelSize);
      }
      std::printf("[ endpoint ] %s t=%g: zero set p95 %.3f voxels, output mesh p95 %.3f voxels, "
                  "%zu triangles, %.2f s\n",
                  p->correspondence.c_str(), t, p95(onField), p95(onMesh), m.triangles.size(), r.seconds);
      EXPECT_LE(p95(onField), 1.0);
      // Resampling onto the world lattice loses sub-voxel tips (ears, horns): reported.
      // The cow's horn tips came out as three specks of a hundredth of a voxel (invisible,
      // but on the tip vertices: mesh p95 2.5 voxels); the blend removes such specks, and
      // the tips' vertices now measure to the horns' lattice-held part (4.8).
      EXPECT_LE(p95(onMesh), 5.0);
      EXPECT_GT(signedVolume(m), 0) << "outward-facing triangles";
    }
  }
}

testing::SegmentedPair& foxMan() {
  static testing::SegmentedPair& p = []() -> testing::SegmentedPair& {
    voxelize(testing::foxToMan());
    return testing::foxToMan();
  }();
  return p;
}

// The other direction: the blend's outer surface at t=0 lies on the source's rest mesh.
// A part's solid reaches past its box (the box of its own vertices) by the triangles that
// touch them; the low-poly fox's Spine01 reaches 11 voxels into the chest, and culling it
// at its box had left a hollow there joined to the outer surface (p95 4.5 voxels).
TEST(Blend, FoxRestUnionLiesOnTheFoxMesh) {
  BlendResult r;
  PlyMesh m = blendRest(foxMan(), 0.0, &r);
  RigFile rig = readRigJson(foxMan().sourceRig);
  PlyMesh rest = readPly(rigMeshPath(foxMan().sourceRig, rig));
  EvalSurface outer = withoutPockets(surface(m));
  std::vector<Vec3> points = sampleSurface(outer, 20000);
  EvalSurface restSurface = surface(rest);
  DistanceStats d = pointDistances(points, restSurface);
  std::printf("[ fox t=0  ] blend -> rest p95 %.3f voxels, max %.3f\n", d.p95 / r.voxelSize,
              d.max / r.voxelSize);
  EXPECT_LE(d.p95 / r.voxelSize, 1.0);
}

// The fox's part-less helpers _rootJoint and b_Root_00 (floor to hip) pair with
// CesiumMan's pelvis together with b_Hip_01, as slivers of it: they must add nothing. A
// sliver's slab of the pelvis, stretched over the long helper, left thin shells along
// it (8 solid pieces at t = 0.4, against 1).
TEST(Blend, FoxHelperSliversLeaveNoShells) {
  for (double t : {0.3, 0.4, 0.5}) {
    BlendResult r;
    PlyMesh m = blendRest(foxMan(), t, &r);
    SurfaceComponents pieces = surfaceComponents(surface(m));
    std::printf("[ pieces   ] fox->cesium_man t=%.1f: %d solid pieces\n", t, pieces.solids);
    EXPECT_EQ(pieces.solids, 1) << t;
  }
}

/// Horse -> mannequin without the correspondence's repairs: the forelegs and arms void.
testing::SegmentedPair& horseMannequin() {
  static std::unique_ptr<testing::SegmentedPair> p = voxelized(testing::makeSegmentedPair(
      "quaternius_horse/Horse.gltf", "kaykit_mannequin_medium/Rig_Medium_MovementBasic.glb",
      "--no-repair"));
  return *p;
}

/// Solid pieces of the rest-pose blend at t, specks included, and how many of them hold at
/// least a voxel's volume.
int solidPieces(testing::SegmentedPair& p, double t, const char* what, int* big) {
  BlendResult r;
  PlyMesh m = blendRest(p, t, &r);
  SurfaceComponents pieces = surfaceComponents(surface(m));
  *big = 0;
  for (double v : pieces.volumes) *big += v >= r.voxelSize * r.voxelSize * r.voxelSize;
  std::printf("[ pieces   ] %s t=%.1f: %d solid pieces, %d of at least a voxel\n", what, t,
              pieces.solids, *big);
  return pieces.solids;
}

// Halfway from a horse to a biped (without repairs) the horse's unmatched parts shrink:
// its tail, its front legs and the IK foot roots beside its legs. They must shrink into the body,
// not float: carried by their anchor's box mapping, scaled toward its centre, and a foot root
// (under the part-less floor bone) by its leg. Every solid piece counts, specks included (the blend
// removes those thinner than a voxel); feet carried by the floor bone: 3 pieces of at least a voxel
// at t=0.5; world-lerped virtual heads: 21.
TEST(Blend, HorseIntoMannequinStaysInOnePiece) {
  for (double t : {0.3, 0.5}) {
    int big = 0;
    EXPECT_EQ(solidPieces(horseMannequin(), t, "horse->mannequin", &big), 1) << t;
    EXPECT_EQ(big, 1) << t;
  }
}

// With the repairs (the defaults) the horse's forelegs pair with the mannequin's arms and its Body
// with the mannequin's hips, spine and chest, so the void spokes of its Body (tail base, rear body,
// neck base) hang from a split bone. They ride with the piece their nearest paired
// sibling hangs from (rear body beside the hind legs on hips), and past the Body's short
// box they keep their offset instead of being stretched with it toward the mannequin's
// torso: 3-5 solid pieces at t = 0.2-0.7 before, the hind legs cut off.
TEST(Blend, RepairedHorseIntoMannequinStaysInOnePiece) {
  static std::unique_ptr<testing::SegmentedPair> p = voxelized(testing::makeSegmentedPair(
      "quaternius_horse/Horse.gltf", "kaykit_mannequin_medium/Rig_Medium_MovementBasic.glb"));
  int armsOnForelegs = 0;
  for (const CorrespondencePair& q : readCorrespondenceJson(p->correspondence).pairs)
    armsOnForelegs += q.source == std::vector<std::string>{"FrontLeg.L"} &&
                      q.target == std::vector<std::string>{"upperarm.l"};
  ASSERT_EQ(armsOnForelegs, 1);
  for (double t : {0.3, 0.5}) {
    int big = 0;
    EXPECT_EQ(solidPieces(*p, t, "horse->mannequin, repaired", &big), 1) << t;
  }
}

/// The unified bones (by name) of the connected piece of `m` that holds `bone`: vertices
/// welded by position, triangles joined through shared vertices.
std::set<std::string> pieceHolding(const PlyMesh& m, const UnifiedSkeleton& u,
                                   const std::string& bone) {
  std::map<std::array<long long, 3>, int> weld;
  std::vector<int> id(m.positions.size()), up;
  for (size_t i = 0; i < m.positions.size(); ++i) {
    const Vec3 q = m.positions[i] * 1e5;
    auto [it, fresh] = weld.insert(
        {{std::llround(q.x), std::llround(q.y), std::llround(q.z)}, static_cast<int>(up.size())});
    if (fresh) up.push_back(it->second);
    id[i] = it->second;
  }
  std::function<int(int)> root = [&](int x) { return up[x] == x ? x : up[x] = root(up[x]); };
  for (const auto& t : m.triangles)
    for (int k = 1; k < 3; ++k) up[root(id[t[k]])] = root(id[t[0]]);
  const int wanted = u.find(bone);
  int piece = -1;
  for (size_t i = 0; i < m.positions.size() && piece < 0; ++i)
    if (m.labels[i] == wanted) piece = root(id[i]);
  std::set<std::string> out;
  for (size_t i = 0; i < m.positions.size(); ++i)
    if (piece >= 0 && root(id[i]) == piece && m.labels[i] >= 0)
      out.insert(u.bones[m.labels[i]].name);
  return out;
}

// The fox's torso against the horse's Body: the horse's rear-body and tail spokes are
// void and carried through the Body's box. Extrapolated past it they left the hind legs
// (5 solid pieces at t = 0.6-0.8); kept at their offset from it, the hind legs stay on the
// body. (What else floats at t = 0.8, besides specks: the horse's front IK hooves, turned
// with the in-between's forearm frames; not asserted.)
TEST(Blend, FoxIntoHorseKeepsItsHindLegsOn) {
  static std::unique_ptr<testing::SegmentedPair> p =
      voxelized(testing::makeSegmentedPair("fox/Fox.glb", "quaternius_horse/Horse.gltf"));
  for (double t : {0.7, 0.8}) {
    int big = 0;
    solidPieces(*p, t, "fox->horse", &big);
    UnifySettings us;
    us.correspondencePath = p->correspondence;
    us.t = t;
    const UnifiedSkeleton u = makeUnified(us).skeleton;
    const std::set<std::string> body = pieceHolding(blendRest(*p, t), u, "b_Hip_01");
    for (const char* leg : {"b_LeftLeg02_016", "b_LeftFoot01_017", "b_LeftFoot02_018",
                            "b_RightLeg02_020", "b_RightFoot01_021", "b_RightFoot02_022"})
      EXPECT_EQ(body.count(leg), 1u) << leg << " at t = " << t;
  }
}

// The KayKit knight's legs against the llama's forelegs, whose lower-leg part has its
// vertices only from 0.56 of the way down the bone (the shin's long triangles reach the
// knee). Mapped from its vertex box, that part started far below the in-between's knee
// and the feet came off (3 solid pieces at t = 0.4-0.8); from a box that reaches back to
// the knee, one.
TEST(Blend, KnightIntoLlamaKeepsItsFeetOn) {
  static std::unique_ptr<testing::SegmentedPair> p = voxelized(
      testing::makeSegmentedPair("kaykit_knight/Knight.glb", "quaternius_llama/Llama.gltf"));
  for (double t : {0.5, 0.7}) {
    int big = 0;
    EXPECT_EQ(solidPieces(*p, t, "kaykit_knight->llama", &big), 1) << t;
  }
}

/// Mean of the vertex-to-surface distances both ways (world units).
double meanChamfer(const PlyMesh& a, const PlyMesh& b) {
  EvalSurface sa = surface(a), sb = surface(b);
  DistanceStats ab = pointDistances(sa.positions, sb), ba = pointDistances(sb.positions, sa);
  return (ab.mean * ab.samples + ba.mean * ba.samples) / static_cast<double>(ab.samples + ba.samples);
}

// 21 steps of t in rest pose: volume and shape change smoothly, and nothing floats off.
// The field is measured with its sealed pockets kept (a cavity that opens to the outside
// at one step changes the enclosed volume by its own, which says nothing of the field's
// smoothness); the default output, pockets filled, must have none and change its shape as
// smoothly.
TEST(Blend, TwentyOneStepsOfTChangeSmoothly) {
  auto& p = horseCow();
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  for (bool keepPockets : {true, false}) {
    std::vector<PlyMesh> m;
    double h = 0;
    for (int i = 0; i <= 20; ++i) {
      BlendResult r;
      m.push_back(blendRest(p, i / 20.0, &r, nullptr, keepPockets));
      h = r.voxelSize;
    }
    std::vector<double> dv, dc;
    int worstSolids = 0, worstPockets = 0;
    for (int i = 0; i <= 20; ++i) {
      // Solid pieces (positive enclosed volume) and sealed inner pockets (negative).
      SurfaceComponents pieces = surfaceComponents(surface(m[i]));
      worstSolids = std::max(worstSolids, pieces.solids);
      worstPockets = std::max(worstPockets, pieces.pockets);
      if (i == 0) continue;
      dv.push_back(std::abs(signedVolume(m[i]) - signedVolume(m[i - 1])));
      dc.push_back(meanChamfer(m[i], m[i - 1]) / h);
    }
    double maxV = *std::max_element(dv.begin(), dv.end()), maxC = *std::max_element(dc.begin(), dc.end());
    std::printf("[ smooth   ] horse->cow, 21 steps, pockets %s: volume step max/median %.2f, Chamfer "
                "step max/median %.2f (median %.3f voxels), most solid pieces %d, most sealed inner "
                "pockets %d\n",
                keepPockets ? "kept" : "filled", maxV / median(dv), maxC / median(dc), median(dc),
                worstSolids, worstPockets);
    if (keepPockets) EXPECT_LE(maxV, 3 * median(dv));
    else EXPECT_EQ(worstPockets, 0);
    EXPECT_LE(maxC, 3 * median(dc)) << (keepPockets ? "kept" : "filled");
    // Both inputs are single shells: at most that + the one floater the issue allows, specks
    // included (the cow's horn tips thinner than a voxel came off as 2 before the blend
    // removed such specks).
    EXPECT_LE(worstSolids, 2);
  }
}

TEST(Blend, InBetweenLiesBetweenTheEndpoints) {
  auto& p = horseCow();
  double v0 = signedVolume(blendRest(p, 0)), v5 = signedVolume(blendRest(p, 0.5)),
         v1 = signedVolume(blendRest(p, 1));
  std::printf("[ volume   ] horse %.3f, t=0.5 %.3f, cow %.3f\n", v0, v5, v1);
  EXPECT_GT(v5, std::min(v0, v1) * 0.9);
  EXPECT_LT(v5, std::max(v0, v1) * 1.1);
}

// Smooth union (off by default) only ever adds material, by at most k/4 where parts meet,
// and leaves the surface on the rest vertices.
TEST(Blend, SmoothUnionAddsAtMostAQuarterRadius) {
  auto& p = horseCow();
  BlendSettings hard;
  blendRest(p, 0, nullptr, &hard);
  BlendSettings smooth = hard;
  smooth.smoothUnion = 2;  // voxels
  BlendField fh(hard), fs(smooth);
  const double k = 2 * fh.voxelSize();
  std::vector<double> onSurface;
  double most = 0;
  int changed = 0;
  std::vector<Vec3> verts = outerVertices(p.sourceRig);
  for (const Vec3& v : verts) {
    for (const Vec3& d : {Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, -1, 0}, Vec3{0, 0, 1}}) {
      Vec3 x = v + d * fh.voxelSize();
      double a = fh.value(x), b = fs.value(x);
      EXPECT_LE(b, a + 1e-9);
      most = std::max(most, a - b);
      changed += a - b > 1e-6 * k;
    }
    onSurface.push_back(std::abs(fs.value(v)) / fh.voxelSize());
  }
  std::printf("[ smooth-u ] k=2 voxels: %d of %zu samples changed, by at most %.3f voxels; zero set p95 "
              "%.3f voxels from the rest vertices\n",
              changed, verts.size() * 4, most / fh.voxelSize(), p95(onSurface));
  EXPECT_LE(most, k / 4 + 1e-9);
  EXPECT_GT(changed, 0);
  EXPECT_LE(p95(onSurface), 1.0);
}

TEST(BlendBadInput, MissingPoseUnknownModeAndBadFlags) {
  auto& p = horseCow();
  blendRest(p, 0.5);
  const std::string bin = std::string(CHARMIX_BIN_DIR) + "/charmix-blend ";
  std::string err;
  EXPECT_EQ(testing::runCommand(bin + "--pose " + p.dir.file("none.json") + " -o " + p.dir.file("x.vdb"), nullptr, &err), 2);
  EXPECT_NE(err.find("none.json"), std::string::npos) << err;
  std::string pose = p.dir.file("p" + std::to_string(0.5) + ".json");
  EXPECT_EQ(testing::runCommand(bin + "--pose " + pose + " -o " + p.dir.file("x.vdb") + " --smooth-union -1", nullptr, &err), 2);
  EXPECT_EQ(testing::runCommand(bin + "--pose " + pose + " -o " + p.dir.file("x.vdb") + " --mode magic", nullptr, &err), 2);
  EXPECT_EQ(testing::runCommand(bin + "--pose " + pose + " -o " + p.dir.file("x.vdb") + " --t 2", nullptr, &err), 2);
  EXPECT_FALSE(std::ifstream(p.dir.file("x.vdb")).good());
}


TEST(BlendBadInput, PartsOfAnotherCharacterOrAPoseOfAnotherSkeletonExitTwo) {
  auto& hc = horseCow();
  auto& km = knightMannequin();
  blendRest(hc, 0.5);
  blendRest(km, 0.5);
  const std::string bin = std::string(CHARMIX_BIN_DIR) + "/charmix-blend ";
  const std::string pose = hc.dir.file("p" + std::to_string(0.5) + ".json");
  const std::string out = hc.dir.file("x.vdb");
  auto parts = [](const std::string& rig) { return rig.substr(0, rig.size() - 8) + "parts.vdb"; };
  std::string err;
  // The cow's parts given as the horse's: refused by the character they come from.
  EXPECT_EQ(testing::runCommand(bin + "--pose " + pose + " --source-parts " + parts(hc.targetRig) + " -o " + out,
                                nullptr, &err),
            2);
  EXPECT_NE(err.find(parts(hc.targetRig)), std::string::npos) << err;
  EXPECT_NE(err.find("source_sha256"), std::string::npos) << err;
  // The knight's parts, another pair's character altogether.
  EXPECT_EQ(testing::runCommand(bin + "--pose " + pose + " --target-parts " + parts(km.sourceRig) + " -o " + out,
                                nullptr, &err),
            2);
  EXPECT_NE(err.find("source_sha256"), std::string::npos) << err;
  // A pose made on the knight -> mannequin skeleton, pointed at the horse -> cow one.
  const std::string other = hc.dir.file("other_pose.json");
  {
    std::ifstream in(km.dir.file("p" + std::to_string(0.5) + ".json"));
    std::stringstream text;
    text << in.rdbuf();
    std::string j = text.str();
    const std::string key = "\"unified\": \"";
    const size_t at = j.find(key);
    ASSERT_NE(at, std::string::npos);
    const size_t end = j.find('"', at + key.size());
    j.replace(at + key.size(), end - at - key.size(), hc.dir.file("u" + std::to_string(0.5) + ".json"));
    std::ofstream(other) << j;
  }
  EXPECT_EQ(testing::runCommand(bin + "--pose " + other + " -o " + out, nullptr, &err), 2);
  EXPECT_NE(err.find("other_pose.json"), std::string::npos) << err;
  EXPECT_NE(err.find("unified_bones"), std::string::npos) << err;
  EXPECT_FALSE(std::ifstream(out).good());
}

}  // namespace
}  // namespace charmix
