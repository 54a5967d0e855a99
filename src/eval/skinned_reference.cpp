#include "eval/skinned_reference.h"

#include <algorithm>
#include <cmath>

#include "core/clip_sampler.h"
#include "core/errors.h"
#include "io/character_reader.h"

namespace charmix {

std::vector<Vec3> skinCharacter(const Character& ch, const Clip* clip, double time,
                                bool keepRootMotion) {
  const Skeleton& sk = ch.skeleton;
  const RestMesh& mesh = ch.mesh;
  if (ch.nodes.empty()) {
    // RigNet input has no node graph: only its rest pose exists.
    if (clip) throw UnsupportedError(ch.source.file, "", "clips need a glTF node graph");
    return mesh.positions;
  }
  const std::vector<Mat4> rest = nodeWorldMatrices(ch, sampleClip(ch, Clip{}, 0), nullptr);
  const std::vector<Mat4> posed =
      clip ? nodeWorldMatrices(ch, sampleClip(ch, *clip, time), clip) : rest;
  std::vector<Mat4> skin(sk.bones.size());
  for (size_t b = 0; b < skin.size(); ++b) {
    const int n = sk.bones[b].node;
    skin[b] = posed[n] * inverseAffine(rest[n]);
  }
  if (!keepRootMotion) {
    // As charmix-pose --root-motion remove: the world x, z of each root's travel taken off
    // its whole subtree (bones follow their parents, so the shift is shared).
    std::vector<Vec3> shift(skin.size());
    for (size_t b = 0; b < skin.size(); ++b) {
      int root = static_cast<int>(b);
      for (size_t up = 0; sk.bones[root].parent >= 0 && up < skin.size(); ++up)
        root = sk.bones[root].parent;
      const Vec3 h = sk.bones[root].head;
      const Vec3 d = transformPoint(skin[root], h) - h;
      shift[b] = {d.x, 0, d.z};
    }
    for (size_t b = 0; b < skin.size(); ++b) {
      skin[b].m[3][0] -= shift[b].x;
      skin[b].m[3][1] -= shift[b].y;
      skin[b].m[3][2] -= shift[b].z;
    }
  }
  std::vector<Vec3> out(mesh.positions.size());
  for (size_t v = 0; v < out.size(); ++v) {
    const SkinInfluences& inf = mesh.influences[v];
    Vec3 p{};
    for (int k = 0; k < kMaxInfluences && inf.bone[k] >= 0; ++k)
      p += transformPoint(skin[inf.bone[k]], inf.rest[k]) * static_cast<double>(inf.weight[k]);
    out[v] = p;
  }
  return out;
}

SkinnedReference skinReference(const SkinReferenceSettings& s) {
  if (!(s.fps > 0 && std::isfinite(s.fps))) throw ConfigError("--fps must be positive");
  if (!(s.frame >= 0 && std::isfinite(s.frame))) throw ConfigError("--frame must be 0 or more");
  Character ch = loadCharacter(s.character);
  SkinnedReference r;
  const Clip* clip = nullptr;
  if (!s.clip.empty() && s.clip != "rest") {
    clip = &findCharacterClip(ch, s.clip, s.character);
    r.time = characterClipTime(*clip, s.frame, s.fps, s.loop, s.character);
    r.clip = clip->name.empty() ? "#" + std::to_string(clip->index) : clip->name;
  } else {
    r.clip = "rest";
  }
  r.surface.file = s.character;
  r.surface.positions = skinCharacter(ch, clip, r.time, s.keepRootMotion);
  r.surface.triangles = ch.mesh.triangles;
  if (r.surface.triangles.empty()) throw InputError(s.character, "meshes", "no triangles");
  return r;
}

}  // namespace charmix
