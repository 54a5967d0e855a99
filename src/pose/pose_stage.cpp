#include "pose/pose_stage.h"

#include <cmath>
#include <optional>

#include "core/clip_sampler.h"
#include "core/errors.h"
#include "core/pose.h"
#include "io/character_reader.h"
#include "io/file_bytes.h"
#include "io/gltf_reader.h"
#include "io/rig_json.h"
#include "io/unified_json.h"
#include "pose/pose_transfer.h"
#include "unify/unify.h"

namespace charmix {
namespace {

PoseSide makeSide(const Skeleton& sk, std::vector<Mat4> deltas) {
  PoseSide s;
  for (const Bone& b : sk.bones) s.bones.push_back(b.name);
  s.world = posedTransforms(sk, deltas);
  s.deltas = std::move(deltas);
  return s;
}

}  // namespace

PoseFile computePose(const PoseSettings& s) {
  if (!(s.fps > 0)) throw ConfigError("--fps must be positive");
  if (s.frame < 0) throw ConfigError("--frame must be 0 or more");
  UnifiedFile uf = readUnifiedJson(s.unifiedPath);
  RigFile srcRig = readRigJson(uf.sourceRig), dstRig = readRigJson(uf.targetRig);
  if (static_cast<size_t>(srcRig.skeleton.size()) != uf.sourceBones.size() ||
      static_cast<size_t>(dstRig.skeleton.size()) != uf.targetBones.size())
    throw InputError(s.unifiedPath, "source.bones", "the rigs changed since this file was made");
  TransferInput in;
  in.unified = &uf.skeleton;
  in.source = &srcRig.skeleton;
  in.target = &dstRig.skeleton;
  in.sourceHeight = srcRig.height;
  in.targetHeight = dstRig.height;
  Skeleton US = asSkeleton(uf.skeleton);

  PoseFile p;
  p.unified = s.unifiedPath;
  p.clip = s.clip.empty() ? "rest" : s.clip;
  p.frame = s.frame;
  p.fps = s.fps;
  p.t = uf.skeleton.t;
  std::vector<Mat4> u = identityDeltas(uf.skeleton.bones.size());
  // The character whose clip poses the shot keeps its own deltas: carried through the
  // unified skeleton and back, a bone split into pieces there would come back swung onto
  // the chord of the pieces at the unified skeleton's t, not as its clip has it.
  std::optional<std::vector<Mat4>> ownSource, ownTarget;
  if (!s.clip.empty()) {
    auto colon = s.clip.find(':');
    std::string where = s.clip.substr(0, colon);
    std::string rest = colon == std::string::npos ? "" : s.clip.substr(colon + 1);
    if (where == "source" || where == "target") {
      const RigFile& rig = where == "source" ? srcRig : dstRig;
      Character ch = loadCharacter(rig.source.file);
      if (ch.source.sha256 != rig.source.sha256)
        throw InputError(rig.source.file, "", "changed since it was segmented (hash differs)");
      const Clip& clip = findCharacterClip(ch, rest, rig.source.file);
      p.time = characterClipTime(clip, s.frame, s.fps, s.loop, rig.source.file);
      std::vector<Mat4> d = clipDeltas(ch, clip, p.time);
      if (!s.keepRootMotion) removeRootMotion(ch.skeleton, d);
      // Exact at the end where the unified skeleton is this character, then sized for
      // the unified skeleton of this file, as every delta in a pose file is.
      const bool src = where == "source";
      UnifySettings us;
      us.correspondencePath = uf.correspondence;
      us.sourceRig = uf.sourceRig;
      us.targetRig = uf.targetRig;
      us.t = src ? 0 : 1;
      const UnifiedSkeleton atEnd = uf.skeleton.t == us.t ? uf.skeleton : makeUnified(us).skeleton;
      u = unifiedFromCharacterExact(in, atEnd, src ? Side::Source : Side::Target, d);
      (where == "source" ? ownSource : ownTarget) = std::move(d);
    } else if (where == "rig") {
      // A clip made on the exported unified rig: its joints are the unified bones by name.
      auto c2 = rest.rfind(':');
      std::string file = rest, name = "#0";
      if (c2 != std::string::npos && c2 > 1) file = rest.substr(0, c2), name = rest.substr(c2 + 1);
      Character ch = readGltfCharacter(file);
      // Carry the clip into the unified bones' own frames, whatever tails the file implies.
      for (Bone& b : ch.skeleton.bones) {
        int k = uf.skeleton.find(b.name);
        if (k < 0) throw InputError(file, "nodes", "joint '" + b.name + "' is not a unified bone");
        b.frame = uf.skeleton.bones[k].frame;
      }
      const Clip& clip = findCharacterClip(ch, name, file);
      p.time = characterClipTime(clip, s.frame, s.fps, s.loop, file);
      std::vector<Mat4> d = clipDeltas(ch, clip, p.time);
      if (!s.keepRootMotion) removeRootMotion(ch.skeleton, d);
      for (size_t i = 0; i < ch.skeleton.bones.size(); ++i) u[uf.skeleton.find(ch.skeleton.bones[i].name)] = d[i];
    } else {
      throw ConfigError("--clip: '" + s.clip + "' must start with source:, target: or rig:");
    }
  }
  p.unifiedSide = makeSide(US, u);
  p.source = makeSide(srcRig.skeleton,
                      ownSource ? *ownSource : characterFromUnified(in, Side::Source, u));
  p.target = makeSide(dstRig.skeleton,
                      ownTarget ? *ownTarget : characterFromUnified(in, Side::Target, u));
  return p;
}

PoseFile runPose(const PoseSettings& s) {
  PoseFile p = computePose(s);
  checkReplaceable(s.outputPath, kPoseFormat, s.force);
  writePoseJson(s.outputPath, p);
  return p;
}

}  // namespace charmix
