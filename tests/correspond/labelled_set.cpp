#include "correspond/labelled_set.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <set>
#include <stdexcept>

#include "io/character_reader.h"

namespace fs = std::filesystem;

namespace charmix::testing {

std::vector<LabelledPair> loadLabelledSet(const std::string& folder) {
  std::vector<std::string> files;
  // CHARMIX_LABELS: another folder of label files for the default set (diagnostics).
  const char* other = std::getenv("CHARMIX_LABELS");
  const std::string dir = folder == "labels" && other
                              ? std::string(other)
                              : std::string(CHARMIX_TEST_DATA) + "/" + folder;
  for (const auto& e : fs::directory_iterator(dir))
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

std::vector<std::string> taggedCharacters() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(std::string(CHARMIX_TEST_DATA) + "/labels/tags"))
    if (e.path().extension() == ".json") out.push_back(e.path().stem().string());
  std::sort(out.begin(), out.end());
  return out;
}

const BoneTags& characterTags(const std::string& character) {
  static std::map<std::string, BoneTags> cache;
  auto it = cache.find(character);
  if (it != cache.end()) return it->second;
  return cache[character] = readBoneTags(std::string(CHARMIX_TEST_DATA) + "/labels/tags/" +
                                         character + ".json");
}

std::vector<LabelledPair> loadTaggedSet(std::vector<std::string> characters) {
  if (characters.empty()) characters = taggedCharacters();
  std::vector<LabelledPair> set;
  for (const std::string& a : characters)
    for (const std::string& b : characters)
      if (a != b) {
        set.push_back(deriveLabels(characterTags(a), characterTags(b)));
        set.back().file = a + "__" + b;
      }
  return set;
}

bool tunedOn(const std::string& character) {
  static const std::set<std::string> first = {
      "cesium_man",       "fox",           "kaykit_animated_character", "kaykit_knight",
      "kaykit_mannequin_medium", "luanti_spider", "quaternius_cow", "quaternius_horse",
      "quaternius_knight", "quaternius_llama", "robot_expressive"};
  return first.count(character) > 0;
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

std::string boneNames(const Skeleton& sk, const std::vector<int>& bones) {
  std::string out;
  for (int b : bones) out += (out.empty() ? "" : ",") + sk.bones[b].name;
  return out;
}

std::string partnersOf(const SkeletonCorrespondence& m, const Skeleton& source,
                       const Skeleton& target, const std::string& bone, bool ofSource) {
  const int i = (ofSource ? source : target).find(bone);
  for (const BonePair& p : m.pairs) {
    const std::vector<int>& mine = ofSource ? p.source : p.target;
    if (std::find(mine.begin(), mine.end(), i) != mine.end())
      return ofSource ? boneNames(target, p.target) : boneNames(source, p.source);
  }
  return "?";
}

std::string partnersOf(const std::string& source, const std::string& target, const CostSettings& c,
                       const std::string& bone) {
  const RigFile& s = characterRig(source);
  const RigFile& d = characterRig(target);
  return partnersOf(correspondSkeletons(s.skeleton, s.height, d.skeleton, d.height, c), s.skeleton,
                    d.skeleton, bone);
}

bool applySetting(CostSettings& c, const std::string& key, const std::string& value) {
  using L = CostSettings::LevelRule;
  using Set = void (*)(CostSettings&, double);
  static const std::map<std::string, Set> setters = {
      {"flatten", [](CostSettings& c, double x) { c.flattenForks = x != 0; }},
      {"levelSkips",
       [](CostSettings& c, double x) { c.levelRule = x != 0 ? L::Skips : L::Absolute; }},
      {"charge", [](CostSettings& c, double x) { c.chargeSkippedBranches = x != 0; }},
      {"countForks", [](CostSettings& c, double x) { c.normalise.levelCountsForks = x != 0; }},
      {"lw", [](CostSettings& c, double x) { c.levelWeight = x; }},
      {"ow", [](CostSettings& c, double x) { c.octantWeight = x; }},
      {"pw", [](CostSettings& c, double x) { c.positionWeight = x; }},
      {"lenw", [](CostSettings& c, double x) { c.lengthWeight = x; }},
      {"dir", [](CostSettings& c, double x) { c.parentDirection = x != 0; }},
      {"leafBranch", [](CostSettings& c, double x) { c.leafBranchPair = x != 0; }},
      {"absorbRoot", [](CostSettings& c, double x) { c.absorbRootRuns = x != 0; }},
      {"bodyShare", [](CostSettings& c, double x) { c.normalise.bodyShare = x; }},
      {"allVoid", [](CostSettings& c, double x) { c.pairWithAllChildrenVoid = x != 0; }},
      {"extent", [](CostSettings& c, double x) { c.normalise.scaleByLargestExtent = x != 0; }},
      {"branchEq1", [](CostSettings& c, double x) { c.branchPairsPayEqOne = x != 0; }},
      {"flattenSkip", [](CostSettings& c, double x) { c.flattenSkipFactor = x; }},
      {"voidGeom", [](CostSettings& c, double x) { c.voidGeometryWeight = x; }},
      {"arc", [](CostSettings& c, double x) { c.arcWeight = x; }},
      {"beq1w", [](CostSettings& c, double x) { c.branchEqOneWeight = x; }},
      {"skipGeom", [](CostSettings& c, double x) { c.skipPaysGeometry = x != 0; }},
      {"chainsVoid", [](CostSettings& c, double x) { c.chainsMayStayVoid = x != 0; }},
      {"beq1terms", [](CostSettings& c, double x) { c.branchEqOneTerms = unsigned(x); }},
      {"bdirw", [](CostSettings& c, double x) { c.branchDirectionWeight = x; }},
      {"dirLimb", [](CostSettings& c, double x) { c.directionSkipsLimbRoots = x != 0; }},
      {"detached", [](CostSettings& c, double x) { c.detachedRootsFollowLimbs = x != 0; }},
      {"absorbFork", [](CostSettings& c, double x) { c.absorbForkRuns = x != 0; }},
      {"latw", [](CostSettings& c, double x) { c.lateralWeight = x; }},
      {"skipGeomF", [](CostSettings& c, double x) { c.skipGeometryFactor = x; }},
      {"repairLimbs", [](CostSettings& c, double x) { c.repairLostLimbs = x != 0; }},
      {"spokeDir", [](CostSettings& c, double x) { c.midlineSpokeDirectionWeight = x; }},
      {"spokesApart", [](CostSettings& c, double x) { c.opposedSpokesStayApart = x != 0; }},
      {"displaced", [](CostSettings& c, double x) { c.repairVoidsDisplacedPartners = x != 0; }},
      {"satGeom", [](CostSettings& c, double x) { c.satellitesPairByGeometry = x != 0; }},
      {"limbCentre", [](CostSettings& c, double x) { c.limbTopsFromLimbCentre = x != 0; }},
      {"bodySpokes", [](CostSettings& c, double x) { c.bodySpokesStayVoid = x != 0; }},
      {"pin", [](CostSettings& c, double x) { c.repairsPinOtherLimbs = x != 0; }},
      {"parts", [](CostSettings& c, double x) { c.bodyPartWeight = x; }},
      {"spineRuns", [](CostSettings& c, double x) { c.spineRunsJoinBelow = x != 0; }},
      {"headChains", [](CostSettings& c, double x) { c.repairHeadChains = x != 0; }},
      {"lostHeads", [](CostSettings& c, double x) { c.repairLostHeads = x != 0; }},
      {"bulkySpokes", [](CostSettings& c, double x) { c.bulkySpokesLeavePairs = x != 0; }},
      {"limbTopsNotSat", [](CostSettings& c, double x) { c.limbTopsNotSatellites = x != 0; }},
      {"repairTips", [](CostSettings& c, double x) { c.repairLostTips = x != 0; }},
  };
  auto it = setters.find(key);
  if (it == setters.end()) return false;
  it->second(c, std::atof(value.c_str()));
  return true;
}

CostSettings settingsFromSpec(const std::string& spec) {
  CostSettings c;
  size_t at = 0;
  while (at < spec.size()) {
    size_t semi = spec.find(';', at);
    std::string item = spec.substr(at, semi == std::string::npos ? std::string::npos : semi - at);
    at = semi == std::string::npos ? spec.size() : semi + 1;
    if (item.empty()) continue;
    size_t eq = item.find('=');
    if (!applySetting(c, item.substr(0, eq), eq == std::string::npos ? "1" : item.substr(eq + 1)))
      throw std::runtime_error("unknown setting " + item);
  }
  return c;
}

}  // namespace charmix::testing
