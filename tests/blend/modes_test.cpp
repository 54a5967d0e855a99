// The three deformed-part modes (rigid, advect, revoxelize) measured against the skinned
// characters: posed by a clip, the blend at t = 0 must follow the skinned source and at
// t = 1 the skinned target (the pose carried onto it), on six pairs of real characters.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>

#include "blend/blend.h"
#include "core/pose.h"
#include "eval/eval_surface.h"
#include "eval/skinned_reference.h"
#include "eval/surface_distance.h"
#include "eval/surface_measures.h"
#include "voxelize/voxelize.h"
#include "io/character_reader.h"
#include "io/rig_json.h"
#include "pose/pose_stage.h"
#include "testkit/pair_fixture.h"
#include "unify/unify.h"
#include "voxelize/triangle_bvh.h"

namespace charmix {
namespace {

struct PosedCase {
  const char* source;
  const char* target;
  const char* clip;  // on the source
  int frame;
};

const PosedCase kCases[] = {
    {"fox/Fox.glb", "cesium_man/CesiumMan.glb", "source:Run", 5},
    {"quaternius_horse/Horse.gltf", "kaykit_mannequin_medium/Rig_Medium_MovementBasic.glb", "source:Walk", 10},
    {"cesium_man/CesiumMan.glb", "quaternius_knight/KnightCharacter.gltf", "source:#0", 10},
    {"quaternius_horse/Horse.gltf", "quaternius_cow/Cow.gltf", "source:Walk", 20},
    {"kaykit_mannequin_medium/Rig_Medium_MovementBasic.glb", "kaykit_knight/Knight.glb", "source:Running_A", 8},
    {"robot_expressive/RobotExpressive.glb", "cesium_man/CesiumMan.glb", "source:Running", 6},
};

double p95(std::vector<double> d) {
  std::sort(d.begin(), d.end());
  return d[static_cast<size_t>(0.95 * (d.size() - 1))];
}

/// Skinned vertices on the outside of the skinned mesh (buried shells would read the
/// distance to whatever covers them, not to themselves).
std::vector<Vec3> outerSkinned(const Character& ch, const std::vector<Mat4>& posed) {
  std::vector<Vec3> v = skinMesh(ch, posed);
  TriangleBvh all(v, ch.mesh.triangles);
  std::vector<Vec3> out;
  for (const Vec3& p : v)
    if (all.windingNumber(p) < 1.0) out.push_back(p);
  return out;
}

TEST(BlendModes, PosedEndpointsFollowTheSkinnedCharacters) {
  std::map<std::string, std::vector<double>> worst;  // mode -> p95 per case and end
  for (const PosedCase& c : kCases) {
    // Owned here: each case's folder is removed when the case is done.
    std::unique_ptr<testing::SegmentedPair> p = testing::makeSegmentedPair(c.source, c.target);
    for (const std::string& rig : {p->sourceRig, p->targetRig}) {
      VoxelizeSettings v;
      v.rigPath = rig;
      v.outputPath = v.rigPath.substr(0, v.rigPath.size() - 8) + "parts.vdb";
      v.force = true;
      runVoxelize(v);
    }
    Character src = loadCharacter(readRigJson(p->sourceRig).source.file);
    Character dst = loadCharacter(readRigJson(p->targetRig).source.file);
    for (double t : {0.0, 1.0}) {
      UnifySettings us;
      us.correspondencePath = p->correspondence;
      us.t = t;
      us.outputPath = p->dir.file("u.json");
      us.force = true;
      runUnify(us);
      PoseSettings ps;
      ps.unifiedPath = us.outputPath;
      ps.clip = c.clip;
      ps.frame = c.frame;
      ps.outputPath = p->dir.file("p.json");
      ps.force = true;
      PoseFile pose = runPose(ps);
      std::vector<Vec3> ref = t == 0 ? outerSkinned(src, pose.source.world) : outerSkinned(dst, pose.target.world);
      for (const char* mode : {"rigid", "advect", "revoxelize"}) {
        BlendSettings bs;
        bs.posePath = ps.outputPath;
        bs.mode = mode;
        BlendField field(bs);
        std::vector<double> err;
        for (const Vec3& x : ref) err.push_back(std::abs(field.value(x)) / field.voxelSize());
        const double e = p95(err);
        worst[mode].push_back(e);
        std::printf("[ posed ] %-28s -> %-28s %s frame %d t=%g %-10s p95 %.3f voxels\n", c.source, c.target,
                    c.clip, c.frame, t, mode, e);
        if (std::string(mode) != "rigid") {
          EXPECT_LE(e, 1.5) << c.source << " -> " << c.target << " t=" << t << " " << mode;
        }
      }
    }
  }
  // Rigid parts are reported, not held to 1.5 voxels: skinning bends geometry at joints
  // that a rigid part cannot follow (the fox's run is the worst case). Both deforming
  // modes must do at least as well as rigid on the worst case.
  auto maxOf = [](const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); };
  std::printf("[ worst ] rigid %.3f, advect %.3f, revoxelize %.3f voxels\n", maxOf(worst["rigid"]),
              maxOf(worst["advect"]), maxOf(worst["revoxelize"]));
  EXPECT_LE(maxOf(worst["revoxelize"]), maxOf(worst["rigid"]));
  EXPECT_LE(maxOf(worst["advect"]), maxOf(worst["rigid"]));
}

// The default mode's first and last frames are the characters themselves, measured the
// strong way against a reference outside the unified rig: the character skinned by the
// same frame of its own clip (charmix-eval --skin), over outer surfaces, distances as p90,
// p99 and the share beyond 3 voxels both ways. Posed as a shot poses (on the unified
// skeleton at t = 0.5), blended at the posing character's end. The pairs hold a chain
// against a split bone, a part-less root run (the wolf's Body), a limb hung from a
// virtual bone (the horse's forelegs under the spider's leg bases) and an 8-bone tail.
TEST(BlendModes, RevoxelizedEndpointsAreTheSkinnedCharacters) {
  struct Case {
    const char* source;
    const char* target;
    const char* clip;  // source:... is measured at t = 0, target:... at t = 1
    int frame;
  };
  const Case cases[] = {
      {"fox/Fox.glb", "cesium_man/CesiumMan.glb", "source:Run", 5},
      {"cesium_man/CesiumMan.glb", "quaternius_wolf/Wolf.gltf", "target:Death", 16},
      {"luanti_spider/gltf_spider_animated.gltf", "quaternius_horse/Horse.gltf", "target:WalkSlow", 0},
      {"quaternius_horse/Horse.gltf", "kaykit_mannequin_medium/Rig_Medium_MovementBasic.glb", "source:Walk", 10},
  };
  for (const Case& c : cases) {
    std::unique_ptr<testing::SegmentedPair> p = testing::makeSegmentedPair(c.source, c.target);
    for (const std::string& rig : {p->sourceRig, p->targetRig}) {
      VoxelizeSettings v;
      v.rigPath = rig;
      v.outputPath = v.rigPath.substr(0, v.rigPath.size() - 8) + "parts.vdb";
      v.force = true;
      runVoxelize(v);
    }
    const bool atSource = std::string(c.clip).rfind("source:", 0) == 0;
    UnifySettings us;
    us.correspondencePath = p->correspondence;
    us.t = 0.5;
    us.outputPath = p->dir.file("u.json");
    us.force = true;
    runUnify(us);
    PoseSettings ps;
    ps.unifiedPath = us.outputPath;
    ps.clip = c.clip;
    ps.frame = c.frame;
    ps.outputPath = p->dir.file("p.json");
    ps.force = true;
    runPose(ps);
    BlendSettings bs;
    bs.posePath = ps.outputPath;
    bs.t = atSource ? 0 : 1;
    bs.outputPath = p->dir.file("f.vdb");
    bs.force = true;
    runBlend(bs);
    EvalSurface blended = withoutPockets(loadEvalSurface(bs.outputPath));
    SkinReferenceSettings sk;
    sk.character = readRigJson(atSource ? p->sourceRig : p->targetRig).source.file;
    sk.clip = std::string(c.clip).substr(7);
    sk.frame = c.frame;
    const EvalSurface ref = skinReference(sk).surface;
    const double h = blended.voxelSize;
    const ChamferDistance d = chamferDistance(blended, ref, 20000, 3 * h, true);
    std::printf("[ endpoint ] %s -> %s %s frame %d t=%d: p90 %.2f / %.2f, p99 %.2f / %.2f voxels, "
                "beyond 3 voxels %.2f %% / %.2f %%\n",
                c.source, c.target, c.clip, c.frame, atSource ? 0 : 1, d.aToB.p90 / h, d.bToA.p90 / h,
                d.aToB.p99 / h, d.bToA.p99 / h, 100 * d.aToB.farShare, 100 * d.bToA.farShare);
    EXPECT_LE(d.p90() / h, 0.5) << c.source << " -> " << c.target;
    EXPECT_LE(d.p99() / h, 1.5) << c.source << " -> " << c.target;
    EXPECT_LE(d.aToB.farShare, 0.005) << c.source << " -> " << c.target;
    EXPECT_LE(d.bToA.farShare, 0.005) << c.source << " -> " << c.target;
  }
}

}  // namespace
}  // namespace charmix
