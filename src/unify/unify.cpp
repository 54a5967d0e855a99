#include "unify/unify.h"

#include <cmath>

#include "core/errors.h"
#include "io/correspondence_json.h"
#include "io/file_bytes.h"
#include "io/gltf_rig_writer.h"
#include "io/rig_json.h"
#include "unify/unified_skeleton.h"

namespace charmix {

UnifiedFile makeUnified(const UnifySettings& s) {
  if (!(s.t >= 0 && s.t <= 1)) throw ConfigError("--t: " + std::to_string(s.t) + " is outside [0, 1]");
  Correspondence corr = readCorrespondenceJson(s.correspondencePath);
  UnifiedFile u;
  u.correspondence = s.correspondencePath;
  u.sourceRig = s.sourceRig.empty() ? corr.source.file : s.sourceRig;
  u.targetRig = s.targetRig.empty() ? corr.target.file : s.targetRig;
  RigFile src = readRigJson(u.sourceRig);
  RigFile dst = readRigJson(u.targetRig);
  checkCovers(corr, src.skeleton, dst.skeleton, s.correspondencePath);
  u.sourceName = src.name;
  u.targetName = dst.name;
  for (const Bone& b : src.skeleton.bones) u.sourceBones.push_back(b.name);
  for (const Bone& b : dst.skeleton.bones) u.targetBones.push_back(b.name);
  u.skeleton = buildUnifiedSkeleton(corr, src, dst, s.t, s.correspondencePath);
  return u;
}

namespace {

/// A box per bone (its lerped part box), rigidly bound, as the animator's proxy.
RigExport proxyRig(const UnifiedSkeleton& U) {
  RigExport r;
  for (const UnifiedBone& k : U.bones) {
    RigExport::Joint j;
    j.name = k.name;
    j.parent = k.parent;
    for (int c = 0; c < 3; ++c)
      for (int row = 0; row < 3; ++row) j.world.m[c][row] = k.frame.m[c][row];
    j.world.m[3][0] = k.head.x;
    j.world.m[3][1] = k.head.y;
    j.world.m[3][2] = k.head.z;
    r.joints.push_back(j);
  }
  const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                        {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (size_t b = 0; b < U.bones.size(); ++b) {
    const UnifiedBone& k = U.bones[b];
    if (k.box.empty()) continue;
    Vec3 e = k.box.extents();
    if (e.x <= 0 || e.y <= 0 || e.z <= 0) continue;  // shrunk away (virtual at its far end)
    int base = static_cast<int>(r.positions.size());
    for (int c = 0; c < 8; ++c) {
      Vec3 l{c & 1 ? k.box.max.x : k.box.min.x, c & 2 ? k.box.max.y : k.box.min.y,
             c & 4 ? k.box.max.z : k.box.min.z};
      r.positions.push_back(k.head + k.frame * l);
      r.vertexJoint.push_back(static_cast<int>(b));
    }
    for (auto& t : f) r.triangles.push_back({base + t[0], base + t[1], base + t[2]});
  }
  return r;
}

}  // namespace

UnifiedFile runUnify(const UnifySettings& s) {
  if (s.outputPath.empty() && s.exportRig.empty())
    throw ConfigError("nothing to write: give -o UNIFIED.json and/or --export-rig FILE.glb");
  UnifiedFile u = makeUnified(s);
  if (!s.outputPath.empty()) checkReplaceable(s.outputPath, kUnifiedFormat, s.force);
  if (!s.exportRig.empty()) checkReplaceable(s.exportRig, "charmix", s.force);
  if (!s.exportRig.empty()) writeRigGlb(s.exportRig, proxyRig(u.skeleton));
  if (!s.outputPath.empty()) writeUnifiedJson(s.outputPath, u);
  return u;
}

}  // namespace charmix
