#include "correspond/labelled_set.h"

#include <algorithm>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "io/character_reader.h"

namespace fs = std::filesystem;

namespace charmix::testing {

std::vector<LabelledPair> loadLabelledSet() {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(std::string(CHARMIX_TEST_DATA) + "/labels"))
    if (e.path().extension() == ".json") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  std::vector<LabelledPair> set;
  for (const std::string& file : files) {
    set.push_back(readCorrespondenceLabels(file));
    set.back().file = fs::path(file).filename().string();
  }
  return set;
}

const RigFile& characterRig(const std::string& name) {
  static std::map<std::string, std::unique_ptr<RigFile>> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return *it->second;
  std::string dir = std::string(CHARMIX_TEST_DATA) + "/characters/" + name;
  std::string model;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::string ext = e.path().extension().string();
    if (ext == ".glb" || ext == ".gltf") model = e.path().string();
  }
  if (model.empty()) throw std::runtime_error("no glTF in " + dir);
  auto rig = std::make_unique<RigFile>(makeRigFile(loadCharacter(model), "rest.ply"));
  return *(cache[name] = std::move(rig));
}

PairScore scorePair(const LabelledPair& labels, const SkeletonCorrespondence& match) {
  const Skeleton& S = characterRig(labels.source).skeleton;
  const Skeleton& D = characterRig(labels.target).skeleton;
  Correspondence named;
  named.source.name = labels.source;
  named.target.name = labels.target;
  for (const BonePair& p : match.pairs) {
    CorrespondencePair& q = named.pairs.emplace_back();
    for (int s : p.source) q.source.push_back(S.bones[s].name);
    for (int d : p.target) q.target.push_back(D.bones[d].name);
  }
  checkLabelsMatch(labels, named);
  return scoreCorrespondence(labels, named);
}

SetScore scoreSet(const std::vector<LabelledPair>& set, const CostSettings& settings) {
  SetScore total;
  for (const LabelledPair& p : set) {
    const RigFile& s = characterRig(p.source);
    const RigFile& d = characterRig(p.target);
    SkeletonCorrespondence m =
        correspondSkeletons(s.skeleton, s.height, d.skeleton, d.height, settings);
    PairScore ps = scorePair(p, m);
    total.perPair.push_back(ps);
    ++total.pairs;
    total.pairsRight += ps.fullyRight();
    total.bones += ps.bones;
    total.bonesRight += ps.bonesRight;
  }
  return total;
}

}  // namespace charmix::testing
