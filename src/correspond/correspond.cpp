#include "correspond/correspond.h"

#include <filesystem>

#include "core/errors.h"
#include "correspond/correspondence_image.h"
#include "correspond/edit_constraints.h"
#include "correspond/lost_limbs.h"
#include "io/correspondence_edits.h"
#include "io/file_bytes.h"
#include "io/image_file.h"
#include "io/ply.h"

namespace charmix {

namespace fs = std::filesystem;

Correspondence toCorrespondence(const SkeletonCorrespondence& match, const RigFile& source,
                                const std::string& sourceFile, const RigFile& target,
                                const std::string& targetFile) {
  Correspondence c;
  c.source = {source.name, sourceFile, source.skeleton.size()};
  c.target = {target.name, targetFile, target.skeleton.size()};
  for (const BonePair& p : match.pairs) {
    CorrespondencePair cp;
    for (int s : p.source) cp.source.push_back(source.skeleton.bones[s].name);
    for (int d : p.target) cp.target.push_back(target.skeleton.bones[d].name);
    cp.kind = pairKind(cp.source.size(), cp.target.size());
    cp.cost = p.cost;
    c.pairs.push_back(cp);
  }
  return c;
}

CorrespondResult runCorrespond(const CorrespondSettings& s) {
  if (s.output.empty()) throw ConfigError("-o correspondence.json is required");
  checkReplaceable(s.output, kCorrespondenceFormat, s.force);
  if (!s.image.empty()) checkReplaceable(s.image, "", s.force);
  if (!s.suggestEdits.empty() && !s.force && fs::exists(s.suggestEdits))
    throw IoError(s.suggestEdits, "exists; pass --force to replace it");
  RigFile src = readRigJson(s.sourceRig);
  RigFile dst = readRigJson(s.targetRig);
  MatchConstraints constraints;
  if (!s.edits.empty())
    constraints = resolveEdits(readCorrespondenceEdits(s.edits), src.skeleton, dst.skeleton);
  // The image needs the meshes; read them before any output exists.
  PlyMesh srcMesh, dstMesh;
  if (!s.image.empty()) {
    srcMesh = readPly(rigMeshPath(s.sourceRig, src));
    dstMesh = readPly(rigMeshPath(s.targetRig, dst));
    if (srcMesh.labels.empty()) srcMesh.labels = src.labels;
    if (dstMesh.labels.empty()) dstMesh.labels = dst.labels;
  }

  CorrespondResult r;
  r.match = correspondSkeletons(src.skeleton, src.height, dst.skeleton, dst.height, s.costs,
                                constraints);
  if (!r.match.feasible)
    throw InputError(s.edits, "pairs",
                     "the forced pairs admit no correspondence that respects both hierarchies");
  r.correspondence = toCorrespondence(r.match, src, s.sourceRig, dst, s.targetRig);
  checkCovers(r.correspondence, src.skeleton, dst.skeleton, s.output);  // an invariant
  r.lostLimbs.file = s.suggestEdits;
  const CorrSkeleton S = normaliseSkeleton(src.skeleton, src.height, s.costs.normalise);
  const CorrSkeleton D = normaliseSkeleton(dst.skeleton, dst.height, s.costs.normalise);
  for (auto [a, b] :
       lostLimbs(src.skeleton, S, dst.skeleton, D, r.match.pairs, s.costs.opposedSpokesStayApart))
    r.lostLimbs.pairs.push_back({src.skeleton.bones[a].name, dst.skeleton.bones[b].name,
                                 "pairs[" + std::to_string(r.lostLimbs.pairs.size()) + "]"});

  if (!s.image.empty()) {
    ImageCharacter a{&src.skeleton, &srcMesh, std::vector<int>(src.skeleton.size(), -1)};
    ImageCharacter b{&dst.skeleton, &dstMesh, std::vector<int>(dst.skeleton.size(), -1)};
    int color = 0;
    for (const BonePair& p : r.match.pairs) {
      if (p.source.empty() || p.target.empty()) continue;  // void stays grey
      for (int x : p.source) a.boneColor[x] = color;
      for (int y : p.target) b.boneColor[y] = color;
      ++color;
    }
    writeImage8(s.image, drawCorrespondence(a, b, s.imageSize));
  }
  if (!s.suggestEdits.empty()) writeCorrespondenceEdits(s.suggestEdits, r.lostLimbs);
  writeCorrespondenceJson(s.output, r.correspondence);
  return r;
}

}  // namespace charmix
