/// @file labelled_set.h
/// @brief The labelled correspondence set (tests/data/labels, format
/// "charmix.correspondence-labels/1") and its scoring: bone-level accuracy and the
/// share of pairs whose every scored bone is right (supplement Table 1's measure), scored
/// by the eval library (eval/correspondence_score.h) as charmix-eval scores files.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "correspond/skeleton_correspondence.h"
#include "eval/correspondence_score.h"
#include "io/rig_json.h"


namespace charmix::testing {

/// A label file of the set; `file` is its name within the labels folder.
using LabelledPair = CorrespondenceLabels;

/// Every labelled pair in CHARMIX_TEST_DATA/`folder`, sorted by file name: "labels" (the
/// 21 pairs of the set) or "labels_all" (the broad set: every ordered pair of the
/// 11 characters, 110, labelled from the same per-character groups by make_labels.py).
std::vector<LabelledPair> loadLabelledSet(const std::string& folder = "labels");

/// The shared character `name` (a folder of CHARMIX_TEST_DATA/characters) as its
/// segment stage would describe it; loaded once per process.
const RigFile& characterRig(const std::string& name);

using PairScore = LabelScore;

PairScore scorePair(const LabelledPair& labels, const SkeletonCorrespondence& match);

struct SetScore {
  int pairsRight = 0, pairs = 0, bonesRight = 0, bones = 0;
  std::vector<PairScore> perPair;
  double pairAccuracy() const { return pairs ? double(pairsRight) / pairs : 0; }
  double boneAccuracy() const { return bones ? double(bonesRight) / bones : 0; }
  /// Parts both characters lose (LabelScore::lost), summed over the pairs.
  size_t partsLost() const {
    size_t n = 0;
    for (const PairScore& p : perPair) n += p.lost.size();
    return n;
  }
};

/// The names of `bones` of `sk`, comma-separated.
std::string boneNames(const Skeleton& sk, const std::vector<int>& bones);

/// The names of the bones paired with `bone` (one of `m`'s source bones when `ofSource`,
/// else one of its target bones), comma-separated: "" when it goes to void, "?" when no
/// pair holds it.
std::string partnersOf(const SkeletonCorrespondence& m, const Skeleton& source,
                       const Skeleton& target, const std::string& bone, bool ofSource = true);
/// partnersOf `bone` of the shared character `source` matched with `target` under `c`.
std::string partnersOf(const std::string& source, const std::string& target, const CostSettings& c,
                       const std::string& bone);

/// Sets the CostSettings field named `key` (short names, see labelled_set.cpp) to `value`;
/// false for an unknown name.
bool applySetting(CostSettings& c, const std::string& key, const std::string& value);
/// Settings from "name=value;name;..." (a bare name means 1).
CostSettings settingsFromSpec(const std::string& spec);

SetScore scoreSet(const std::vector<LabelledPair>& set, const CostSettings& settings);

/// The defaults without the body-part term (CostSettings::bodyPartWeight = 0): the
/// geometric costs and the repairs, whose rules and the edit files of tests/data/edits
/// were measured on them.
inline CostSettings geometricCosts() {
  CostSettings c;
  c.bodyPartWeight = 0;
  return c;
}

/// The characters with a bone-tag file (CHARMIX_TEST_DATA/labels/tags), sorted.
std::vector<std::string> taggedCharacters();
/// The tags of `character`; loaded once per process.
const BoneTags& characterTags(const std::string& character);
/// The labels of every ordered pair of `characters` (all tagged characters when empty),
/// derived from their tags (deriveLabels), sorted by source then target.
std::vector<LabelledPair> loadTaggedSet(std::vector<std::string> characters = {});

/// The characters the correspondence defaults were tuned on (the first 11 bundled, whose
/// pairs are tests/data/labels and labels_all); the others are out of sample.
bool tunedOn(const std::string& character);

}  // namespace charmix::testing
