#include "blend/part_colours.h"

#include <vector>

#include "core/base_colour.h"
#include "core/errors.h"
#include "core/pose.h"
#include "io/character_reader.h"
#include "io/rig_json.h"
#include "io/vdb_parts.h"
#include "voxelize/triangle_bvh.h"

namespace charmix {

struct PartColours::Impl {
  Character character;
  struct Patch {
    std::unique_ptr<TriangleBvh> bvh;
    std::vector<Vec3> local;                   // the patch's vertices, bone-local
    std::vector<std::array<int, 3>> corners;   // into `local`
    std::vector<int> triangle;                 // patch triangle -> rest-mesh triangle
  };
  std::vector<Patch> patches;  // per part of the field set
  Vec3 mean{1, 1, 1};
};

PartColours::~PartColours() = default;

PartColours::PartColours(const std::string& rigPath, const PartFieldSet& parts,
                         const std::vector<Mat4>* posed)
    : impl_(std::make_unique<Impl>()) {
  const RigFile rig = readRigJson(rigPath);
  Impl& I = *impl_;
  I.character = loadCharacter(rig.source.file, true);
  const Character& ch = I.character;
  if (ch.source.sha256 != rig.source.sha256)
    throw InputError(rig.source.file, "", "changed since it was segmented (hash differs)");
  const RestMesh& m = ch.mesh;
  if (m.positions.size() != rig.labels.size())
    throw InputError(rigPath, "labels", "does not match the mesh of " + rig.source.file);
  if (!m.baseColours.empty()) {
    Vec3 sum;
    for (const Vec3& c : m.baseColours) sum += c;
    I.mean = sum / double(m.baseColours.size());
  }
  const Skeleton& sk = rig.skeleton;
  if (posed && posed->size() != sk.bones.size())
    throw InputError(rigPath, "bones", "the pose has " + std::to_string(posed->size()) +
                                           " bones for this rig's " + std::to_string(sk.size()));
  std::vector<Vec3> skinned;
  std::vector<Mat4> toLocal;
  if (posed) {
    skinned = skinMesh(ch, *posed);
    for (const Mat4& p : *posed) toLocal.push_back(inverseAffine(p));
  }
  I.patches.resize(parts.parts().size());
  std::vector<int> slot(m.positions.size(), -1);
  for (size_t p = 0; p < parts.parts().size(); ++p) {
    const int bone = sk.find(parts.parts()[p].bone);
    if (bone < 0) continue;
    Impl::Patch& patch = I.patches[p];
    std::vector<int> used;
    for (size_t t = 0; t < m.triangles.size(); ++t) {
      const auto& tri = m.triangles[t];
      if (rig.labels[tri[0]] != bone && rig.labels[tri[1]] != bone && rig.labels[tri[2]] != bone) continue;
      std::array<int, 3> c;
      for (int k = 0; k < 3; ++k) {
        int& s = slot[tri[k]];
        if (s < 0) {
          s = static_cast<int>(patch.local.size());
          patch.local.push_back(posed ? transformPoint(toLocal[bone], skinned[tri[k]])
                                      : sk.toLocal(bone, m.positions[tri[k]]));
          used.push_back(tri[k]);
        }
        c[k] = s;
      }
      patch.corners.push_back(c);
      patch.triangle.push_back(static_cast<int>(t));
    }
    for (int v : used) slot[v] = -1;
    if (!patch.corners.empty()) patch.bvh = std::make_unique<TriangleBvh>(patch.local, patch.corners);
  }
}

Vec3 PartColours::at(int part, Vec3 local) const {
  const Impl& I = *impl_;
  if (part < 0 || part >= static_cast<int>(I.patches.size()) || !I.patches[part].bvh) return I.mean;
  const Impl::Patch& p = I.patches[part];
  int nearest = -1;
  p.bvh->distance(local, &nearest);
  if (nearest < 0) return I.mean;
  const auto& c = p.corners[nearest];
  const Vec3 w = closestBarycentric(local, p.local[c[0]], p.local[c[1]], p.local[c[2]]);
  return surfaceBaseColour(I.character, I.character.mesh.triangles[p.triangle[nearest]], w);
}

const std::vector<std::string>& PartColours::warnings() const { return impl_->character.warnings; }

}  // namespace charmix
