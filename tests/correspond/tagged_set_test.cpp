// The tagged set: every ordered pair of the bundled characters, labelled by the two
// characters' bone tags (tests/data/labels/tags), scored in sample (pairs of the characters
// the defaults were tuned on) and out of sample (pairs involving the others), and with
// settings chosen leaving one character out.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <set>

#include "correspond/body_plan.h"
#include "correspond/satellites.h"
#include "correspond/labelled_set.h"

namespace charmix::testing {
namespace {

struct Tally {
  int pairs = 0, pairsRight = 0, bones = 0, bonesRight = 0;
  size_t lost = 0;
  void add(const PairScore& p) {
    ++pairs;
    pairsRight += p.fullyRight();
    bones += p.bones;
    bonesRight += p.bonesRight;
    lost += p.lost.size();
  }
  double pairShare() const { return pairs ? double(pairsRight) / pairs : 0; }
  double boneShare() const { return bones ? double(bonesRight) / bones : 0; }
  std::string text() const {
    char b[160];
    std::snprintf(b, sizeof b, "%3d/%-3d pairs (%5.1f%%)  %5d/%-5d bones (%5.1f%%)  lost %zu",
                  pairsRight, pairs, 100 * pairShare(), bonesRight, bones, 100 * boneShare(),
                  lost);
    return b;
  }
};

bool inSample(const LabelledPair& p) { return tunedOn(p.source) && tunedOn(p.target); }

/// The settings leave-one-character-out chooses among: the defaults and the choices a
/// user has (repairs off), and the few weights the defaults were tuned by.
struct Candidate {
  const char* name;
  std::function<void(CostSettings&)> change;
};
std::vector<Candidate> candidates() {
  return {
      {"defaults", [](CostSettings&) {}},
      {"no repairs", [](CostSettings& c) { c.repairsOff(); }},
      {"spoke direction 1.25", [](CostSettings& c) { c.midlineSpokeDirectionWeight = 1.25; }},
      {"spoke direction 2.5", [](CostSettings& c) { c.midlineSpokeDirectionWeight = 2.5; }},
      {"lateral 2", [](CostSettings& c) { c.lateralWeight = 2; }},
      {"lateral 4", [](CostSettings& c) { c.lateralWeight = 4; }},
      {"flatten skip 0.5", [](CostSettings& c) { c.flattenSkipFactor = 0.5; }},
      {"flatten skip 0.75", [](CostSettings& c) { c.flattenSkipFactor = 0.75; }},
      {"body share 0.6", [](CostSettings& c) { c.normalise.bodyShare = 0.6; }},
      {"body share 0.9", [](CostSettings& c) { c.normalise.bodyShare = 0.9; }},
      {"pair with all children void", [](CostSettings& c) { c.pairWithAllChildrenVoid = true; }},
      {"body share off", [](CostSettings& c) { c.normalise.bodyShare = 0; }},
      {"body parts off", [](CostSettings& c) { c.bodyPartWeight = 0; }},
      {"body parts 3", [](CostSettings& c) { c.bodyPartWeight = 3; }},
      {"body parts 30", [](CostSettings& c) { c.bodyPartWeight = 30; }},
  };
}

}  // namespace

TEST(TaggedSet, EveryBoneIsTaggedAndHelpersAreExactlyThePartless) {
  const std::vector<std::string> names = taggedCharacters();
  EXPECT_EQ(names.size(), 19u);
  for (const std::string& n : names) {
    const BoneTags& t = characterTags(n);
    EXPECT_EQ(t.character, n);
    const Skeleton& sk = characterRig(n).skeleton;
    EXPECT_EQ(t.tags.size(), sk.bones.size()) << n;
    for (const Bone& b : sk.bones) {
      auto it = t.tags.find(b.name);
      ASSERT_NE(it, t.tags.end()) << n << ": " << b.name << " has no tag";
      EXPECT_EQ(tagRole(it->second).family == "helper", b.partVertices == 0)
          << n << ": " << b.name;
    }
  }
}

TEST(TaggedSet, QuadrupedForelegsMeetArmsAndHoovesHands) {
  // The convention itself, on one pair: the fox's fore paw may pair with a hand (fore,
  // level 1) and must not go void against CesiumMan's; its tail must go void.
  CorrespondenceLabels l = deriveLabels(characterTags("fox"), characterTags("cesium_man"));
  EXPECT_EQ(l.sourceGroups.at("leg.front.L").accept, std::vector<std::string>{"arm.L"});
  EXPECT_EQ(l.sourceGroups.at("foot.front.L").accept, std::vector<std::string>{"hand.L"});
  EXPECT_FALSE(l.sourceGroups.at("foot.front.L").voidOk);
  EXPECT_TRUE(l.sourceGroups.at("tail").accept.empty());
  EXPECT_EQ(l.sourceHelpers, (std::map<std::string, std::string>{{"_rootJoint", "spine"},
                                                                  {"b_Root_00", "spine"}}));
  // The wolf's ears (head, level 2) meet CesiumMan's head, which has no such parts, and
  // may go void; the adventurer's fingers meet the Quaternius knight's.
  CorrespondenceLabels w =
      deriveLabels(characterTags("quaternius_wolf"), characterTags("cesium_man"));
  EXPECT_EQ(w.sourceGroups.at("ear.L").accept, std::vector<std::string>{"head"});
  EXPECT_TRUE(w.sourceGroups.at("ear.L").voidOk);
  EXPECT_EQ(w.sourceGroups.at("neck").accept, std::vector<std::string>{"neck"});
  CorrespondenceLabels a = deriveLabels(characterTags("quaternius_adventurer_man"),
                                        characterTags("quaternius_knight"));
  EXPECT_EQ(a.sourceGroups.at("finger.R").accept, std::vector<std::string>{"finger.R"});
  EXPECT_FALSE(a.sourceGroups.at("finger.R").voidOk);
  // A spider has two fore limbs a side against one arm: either may go void.
  CorrespondenceLabels s =
      deriveLabels(characterTags("luanti_spider"), characterTags("cesium_man"));
  EXPECT_EQ(s.sourceGroups.at("leg2.L").accept,
            (std::vector<std::string>{"arm.L", "hand.L"}));
  EXPECT_TRUE(s.sourceGroups.at("leg2.L").voidOk);
}

// The defaults over every ordered pair, split in sample and out of sample. The floors are
// the out-of-sample figures measured with the defaults (docs/correspondence.md's table).
TEST(TaggedSet, InSampleAndOutOfSample) {
  auto set = loadTaggedSet();
  ASSERT_EQ(set.size(), 342u);
  // CHARMIX_SETTINGS: other settings to score ("name=value;...", settingsFromSpec; the
  // floors below then do not apply).
  const char* spec = std::getenv("CHARMIX_SETTINGS");
  SetScore score = scoreSet(set, settingsFromSpec(spec ? spec : ""));
  Tally in, out;
  for (size_t i = 0; i < set.size(); ++i) {
    const PairScore& p = score.perPair[i];
    (inSample(set[i]) ? in : out).add(p);
    if (!p.fullyRight()) {
      std::printf("%-62s %4d/%-4d\n", set[i].file.c_str(), p.bonesRight, p.bones);
      for (const std::string& w : p.wrong) std::printf("      %s\n", w.c_str());
      for (const std::string& w : p.lost) std::printf("      lost %s\n", w.c_str());
    }
  }
  std::printf("in sample      %s\nout of sample  %s\n", in.text().c_str(), out.text().c_str());
  EXPECT_EQ(in.pairs, 110);
  EXPECT_EQ(out.pairs, 232);
  if (spec) return;
  // Floors at the out-of-sample figures measured with the defaults: no pair of the eight
  // new characters fully right yet, 78.5% of their bones, 119 parts lost (65.5% and 320
  // without the body-part term).
  EXPECT_GE(out.bonesRight, 9695);
  EXPECT_LE(out.lost, 119u);
}

// Leave one character out: for each character, the candidate settings are ranked on the
// pairs that do not involve it (bones right, then pairs fully right: with
// 0-5% of pairs fully right, a pair count moves with single bones) and the best is
// scored on the pairs that do (out of sample) beside its score on the pairs it was
// chosen on (in sample). Each pair is scored twice, once per character it involves.
// With CHARMIX_TABLE=FILE the table is also written there as Markdown (docs/
// correspondence.md holds a copy).
TEST(TaggedSet, LeaveOneCharacterOut) {
  auto set = loadTaggedSet();
  const std::vector<Candidate> cs = candidates();
  std::vector<SetScore> scores;
  for (const Candidate& c : cs) {
    CostSettings s;
    c.change(s);
    scores.push_back(scoreSet(set, s));
  }
  Tally heldOut, chosenOn, defaultsIn, defaultsOut;
  for (size_t i = 0; i < set.size(); ++i)
    (inSample(set[i]) ? defaultsIn : defaultsOut).add(scores[0].perPair[i]);
  std::string md =
      "| left out | settings chosen | in sample (pairs without it) | out of sample (its pairs) |\n"
      "|---|---|---|---|\n";
  for (const std::string& left : taggedCharacters()) {
    auto involves = [&](const LabelledPair& p) { return p.source == left || p.target == left; };
    size_t best = 0;
    std::pair<int, int> bestKey{-1, -1};
    Tally bestTrain;
    for (size_t k = 0; k < cs.size(); ++k) {
      Tally train;
      for (size_t i = 0; i < set.size(); ++i)
        if (!involves(set[i])) train.add(scores[k].perPair[i]);
      std::pair<int, int> key{train.bonesRight, train.pairsRight};
      if (key > bestKey) bestKey = key, best = k, bestTrain = train;
    }
    Tally mine;
    for (size_t i = 0; i < set.size(); ++i)
      if (involves(set[i])) mine.add(scores[best].perPair[i]);
    heldOut.pairs += mine.pairs, heldOut.pairsRight += mine.pairsRight;
    heldOut.bones += mine.bones, heldOut.bonesRight += mine.bonesRight, heldOut.lost += mine.lost;
    chosenOn.pairs += bestTrain.pairs, chosenOn.pairsRight += bestTrain.pairsRight;
    chosenOn.bones += bestTrain.bones, chosenOn.bonesRight += bestTrain.bonesRight;
    chosenOn.lost += bestTrain.lost;
    md += "| " + left + " | " + cs[best].name + " | " + bestTrain.text() + " | " + mine.text() +
          " |\n";
  }
  md += "| **all, leave one out** | | " + chosenOn.text() + " | " + heldOut.text() + " |\n";
  md += "| **defaults** | defaults | " + defaultsIn.text() + " (the first 11 characters) | " +
        defaultsOut.text() + " (pairs with the 8 new) |\n";
  std::printf("%s", md.c_str());
  for (size_t k = 0; k < cs.size(); ++k) {
    Tally all;
    for (const PairScore& p : scores[k].perPair) all.add(p);
    std::printf("all pairs, %-28s %s\n", cs[k].name, all.text().c_str());
  }
  if (const char* file = std::getenv("CHARMIX_TABLE")) {
    FILE* f = std::fopen(file, "w");
    ASSERT_NE(f, nullptr) << file;
    std::fputs(md.c_str(), f);
    std::fclose(f);
  }
  EXPECT_EQ(heldOut.pairs, 2 * 342);
  // Floors at the leave-one-out figures measured (docs/correspondence.md).
  EXPECT_GE(heldOut.pairsRight, 12);
  EXPECT_GE(heldOut.bonesRight, 28330);
  EXPECT_LE(heldOut.lost, 436u);
}

}  // namespace charmix::testing

namespace charmix::testing {

// The body parts read off each character's skeleton and geometry (correspond/body_plan.h,
// which sees no bone names) against its tags: the share of bones with geometry whose
// inferred family (side included) and level are the tag's. A tail and an abdomen count as
// one part, as the convention pairs them.
TEST(TaggedSet, InferredBodyPartsAgreeWithTheTags) {
  int right = 0, scored = 0;
  for (const std::string& n : taggedCharacters()) {
    const RigFile& rig = characterRig(n);
    const CorrSkeleton c = normaliseSkeleton(rig.skeleton, rig.height);
    const std::vector<std::string> parts = inferBodyParts(rig.skeleton, c);
    const BoneTags& tags = characterTags(n);
    int mine = 0, mineRight = 0;
    std::string wrong;
    for (int i = 0; i < rig.skeleton.size(); ++i) {
      const std::string& tag = tags.tags.at(rig.skeleton.bones[i].name);
      TagRole want = tagRole(tag), got = tagRole(parts[i]);
      if (want.family == "helper") continue;
      auto norm = [](const std::string& t, TagRole r) {
        return t == "abdomen" ? std::string("tail") : r.family;
      };
      ++mine;
      const bool ok = norm(tag, want) == norm(parts[i], got) && want.level == got.level;
      mineRight += ok;
      if (!ok) wrong += " " + rig.skeleton.bones[i].name + "=" + parts[i] + "(" + tag + ")";
    }
    std::printf("%-32s %3d/%-3d%s\n", n.c_str(), mineRight, mine, wrong.c_str());
    if (const char* dump = std::getenv("CHARMIX_DUMP_PARTS"); dump && n == dump)
      for (auto [top, at] : satellites(rig.skeleton, c).tops)
        std::printf("  satellite %s -> %s\n", rig.skeleton.bones[top].name.c_str(),
                    rig.skeleton.bones[at].name.c_str());
    if (const char* dump = std::getenv("CHARMIX_DUMP_PARTS"); dump && n == dump)
      for (int i = 0; i < rig.skeleton.size(); ++i) {
        const auto& nd = c.nodes[i];
        std::printf("  %-22s parent %-22s v %5d  head %6.3f %6.3f %6.3f  tail %6.3f %6.3f %6.3f len %.3f box %.3f %.3f %.3f %s / %s\n",
                    rig.skeleton.bones[i].name.c_str(),
                    rig.skeleton.bones[i].parent >= 0 ? rig.skeleton.bones[rig.skeleton.bones[i].parent].name.c_str() : "-",
                    rig.skeleton.bones[i].partVertices, nd.headInSpineFrame.x, nd.headInSpineFrame.y,
                    nd.headInSpineFrame.z, nd.tailInSpineFrame.x, nd.tailInSpineFrame.y,
                    nd.tailInSpineFrame.z, nd.length,
                    rig.skeleton.bones[i].part.empty() ? 0.0 : rig.skeleton.bones[i].part.extents().x / rig.height,
                    rig.skeleton.bones[i].part.empty() ? 0.0 : rig.skeleton.bones[i].part.extents().y / rig.height,
                    rig.skeleton.bones[i].part.empty() ? 0.0 : rig.skeleton.bones[i].part.extents().z / rig.height,
                    parts[i].c_str(),
                    tags.tags.at(rig.skeleton.bones[i].name).c_str());
      }
    right += mineRight, scored += mine;
  }
  std::printf("inferred body parts: %d/%d bones with geometry\n", right, scored);
  // Measured: 439 of 486 (90%); the misses are levels (a fox's long metatarsal counted
  // as leg, palms as fingers), a Quaternius animal's Shoulders as neck, a bat's body.
  EXPECT_GE(right, 439);
  EXPECT_EQ(scored, 486);
}

}  // namespace charmix::testing
