#include "correspond/labelled_set.h"

#include <algorithm>
#include <filesystem>
#include <memory>
#include <set>
#include <stdexcept>

#include "io/character_reader.h"
#include "io/file_bytes.h"
#include "io/json_fields.h"

namespace fs = std::filesystem;

namespace charmix::testing {
namespace {

std::map<std::string, LabelGroup> readGroups(const JsonField& f) {
  std::map<std::string, LabelGroup> out;
  for (auto it = f.json().begin(); it != f.json().end(); ++it) {
    JsonField g = f[it.key()];
    LabelGroup lg;
    for (size_t i = 0; i < g["bones"].size(); ++i) lg.bones.push_back(g["bones"][i].string());
    for (size_t i = 0; i < g["accept"].size(); ++i) lg.accept.push_back(g["accept"][i].string());
    lg.voidOk = g["void_ok"].boolean();
    out[it.key()] = lg;
  }
  return out;
}

}  // namespace

std::vector<LabelledPair> loadLabelledSet() {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(std::string(CHARMIX_TEST_DATA) + "/labels"))
    if (e.path().extension() == ".json") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  std::vector<LabelledPair> set;
  for (const std::string& file : files) {
    std::vector<unsigned char> bytes = readFileBytes(file);
    nlohmann::json doc = JsonField::parse(std::string(bytes.begin(), bytes.end()), file);
    JsonField root(doc, file, "");
    root["format"].expectString("charmix.correspondence-labels/1");
    LabelledPair p;
    p.file = fs::path(file).filename().string();
    p.source = root["source"].string();
    p.target = root["target"].string();
    p.identity = root["identity"].boolean();
    p.sourceGroups = readGroups(root["source_groups"]);
    p.targetGroups = readGroups(root["target_groups"]);
    set.push_back(p);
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
  // Partners of every bone, by name, from the pairs.
  std::map<std::string, std::vector<std::string>> partnerS, partnerD;
  for (const BonePair& p : match.pairs) {
    for (int s : p.source) {
      auto& v = partnerS[S.bones[s].name];
      for (int d : p.target) v.push_back(D.bones[d].name);
    }
    for (int d : p.target) {
      auto& v = partnerD[D.bones[d].name];
      for (int s : p.source) v.push_back(S.bones[s].name);
    }
  }
  PairScore score;
  auto side = [&](const std::map<std::string, LabelGroup>& mine,
                  const std::map<std::string, LabelGroup>& theirs,
                  std::map<std::string, std::vector<std::string>>& partners, const char* tag) {
    for (const auto& [name, g] : mine) {
      std::set<std::string> allowed;
      for (const std::string& a : g.accept) {
        auto t = theirs.find(a);
        if (t != theirs.end()) allowed.insert(t->second.bones.begin(), t->second.bones.end());
      }
      for (const std::string& bone : g.bones) {
        const std::vector<std::string>& got = partners[bone];
        bool right;
        if (g.accept.empty())
          right = got.empty();
        else if (got.empty())
          right = g.voidOk;
        else
          right = std::all_of(got.begin(), got.end(),
                              [&](const std::string& x) { return allowed.count(x) > 0; });
        ++score.bones;
        if (right) {
          ++score.bonesRight;
        } else {
          std::string w = std::string(tag) + ":" + bone + " ->";
          for (const std::string& x : got) w += " " + x;
          if (got.empty()) w += " void";
          score.wrong.push_back(w);
        }
      }
    }
  };
  side(labels.sourceGroups, labels.targetGroups, partnerS, "src");
  side(labels.targetGroups, labels.sourceGroups, partnerD, "dst");
  return score;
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
