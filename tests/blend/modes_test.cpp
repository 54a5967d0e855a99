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

}  // namespace
}  // namespace charmix
