// Correspondence scoring against label files: a file against itself, against a copy with
// sides swapped, and hand-made cases with exact counts.
#include <gtest/gtest.h>

#include <set>

#include "core/errors.h"
#include "eval/correspondence_score.h"
#include "testkit/temp_dir.h"

namespace charmix {
namespace {

/// The correspondence a label file describes: each source group paired with the bones of
/// the groups it accepts (groups that accept nothing go to void).
Correspondence fromLabels(const CorrespondenceLabels& l) {
  Correspondence c;
  std::set<std::string> pairedTargets;
  for (const auto& [name, g] : l.sourceGroups) {
    CorrespondencePair p;
    p.source = g.bones;
    for (const std::string& a : g.accept)
      for (const std::string& b : l.targetGroups.at(a).bones)
        if (pairedTargets.insert(b).second) p.target.push_back(b);
    c.pairs.push_back(p);
  }
  for (const auto& [name, g] : l.targetGroups)
    for (const std::string& b : g.bones)
      if (!pairedTargets.count(b)) c.pairs.push_back({"one_to_void", {}, {b}});
  return c;
}

std::string labelsPath(const std::string& file) {
  return std::string(CHARMIX_TEST_DATA) + "/labels/" + file;
}

TEST(CorrespondenceScore, ALabelFileScoresItselfFullyRight) {
  for (const char* file : {"cesium_man__quaternius_knight.json", "fox__quaternius_horse.json",
                           "quaternius_horse__quaternius_cow.json"}) {
    CorrespondenceLabels l = readCorrespondenceLabels(labelsPath(file));
    Correspondence c = fromLabels(l);
    checkLabelsMatch(l, c);
    LabelScore s = scoreCorrespondence(l, c);
    int bones = 0;
    for (const auto* side : {&l.sourceGroups, &l.targetGroups})
      for (const auto& [name, g] : *side) bones += static_cast<int>(g.bones.size());
    EXPECT_EQ(s.bones, bones) << file;
    EXPECT_EQ(s.bonesRight, bones) << file;
    EXPECT_TRUE(s.fullyRight()) << file;
    EXPECT_TRUE(s.wrong.empty()) << file;
  }
}

TEST(CorrespondenceScore, SwappingLeftAndRightMakesExactlyThoseBonesWrong) {
  CorrespondenceLabels l =
      readCorrespondenceLabels(labelsPath("cesium_man__quaternius_knight.json"));
  Correspondence c = fromLabels(l);
  // The copy swaps the target's left and right arms: the answer pairs arm.L with what the
  // copy calls arm.R.
  CorrespondenceLabels swapped = l;
  ASSERT_TRUE(l.targetGroups.count("arm.L") && l.targetGroups.count("arm.R"));
  std::swap(swapped.targetGroups["arm.L"].bones, swapped.targetGroups["arm.R"].bones);
  LabelScore s = scoreCorrespondence(swapped, c);
  const int arms = static_cast<int>(
      l.sourceGroups.at("arm.L").bones.size() + l.sourceGroups.at("arm.R").bones.size() +
      l.targetGroups.at("arm.L").bones.size() + l.targetGroups.at("arm.R").bones.size());
  EXPECT_GT(arms, 4);
  EXPECT_EQ(s.bones - s.bonesRight, arms);
  EXPECT_FALSE(s.fullyRight());
  EXPECT_EQ(static_cast<int>(s.wrong.size()), arms);
}

CorrespondenceLabels twoArms() {
  CorrespondenceLabels l;
  l.file = "hand.json";
  l.sourceGroups["body"] = {{"spine", "chest"}, {"body"}, false};
  l.sourceGroups["arm.L"] = {{"armL"}, {"arm.L"}, false};
  l.sourceGroups["arm.R"] = {{"armR"}, {"arm.R"}, false};
  l.sourceGroups["tail"] = {{"tail"}, {}, false};  // the target has none: must go to void
  l.targetGroups["body"] = {{"torso"}, {"body"}, true};
  l.targetGroups["arm.L"] = {{"upperL", "lowerL"}, {"arm.L"}, true};  // void_ok: longer chain
  l.targetGroups["arm.R"] = {{"upperR", "lowerR"}, {"arm.R"}, false};
  return l;
}

TEST(CorrespondenceScore, VoidIsRightOnlyWhereTheOtherSideHasNothingOrVoidIsAllowed) {
  CorrespondenceLabels l = twoArms();
  Correspondence c;
  c.pairs = {{"one_to_many", {"spine", "chest"}, {"torso"}},
             {"one_to_one", {"armL"}, {"upperL"}},
             {"one_to_void", {}, {"lowerL"}},  // void_ok: right
             {"one_to_one", {"armR"}, {"upperR"}},
             {"one_to_void", {}, {"lowerR"}},  // not allowed: wrong
             {"one_to_void", {"tail"}, {}}};   // right
  LabelScore s = scoreCorrespondence(l, c);
  EXPECT_EQ(s.bones, 10);
  EXPECT_EQ(s.bonesRight, 9);
  ASSERT_EQ(s.wrong.size(), 1u);
  EXPECT_EQ(s.wrong[0], "dst:lowerR -> void");
  // The tail paired with an arm: the tail (accepts nothing) and that arm bone are wrong.
  c.pairs[5] = {"one_to_one", {"tail"}, {"lowerR"}};
  c.pairs[4] = {"one_to_void", {}, {}};
  s = scoreCorrespondence(l, c);
  EXPECT_EQ(s.bonesRight, 8);
  EXPECT_EQ(s.wrong[0], "src:tail -> lowerR");
  EXPECT_EQ(s.wrong[1], "dst:lowerR -> tail");
}

// A limb with more bones than its counterpart may lose bones (void_ok), but not vanish
// from both characters: the left arm void on both sides is every bone right and yet a
// lost part, so the pair is not fully right; one real pair between them mends it.
TEST(CorrespondenceScore, APartVoidOnBothSidesIsLost) {
  CorrespondenceLabels l = twoArms();
  l.sourceGroups["arm.L"].voidOk = true;
  Correspondence c;
  c.pairs = {{"one_to_many", {"spine", "chest"}, {"torso"}},
             {"one_to_void", {"armL"}, {}},
             {"one_to_void", {}, {"upperL"}},
             {"one_to_void", {}, {"lowerL"}},
             {"one_to_many", {"armR"}, {"upperR", "lowerR"}},
             {"one_to_void", {"tail"}, {}}};
  LabelScore s = scoreCorrespondence(l, c);
  EXPECT_EQ(s.bonesRight, s.bones);
  ASSERT_EQ(s.lost.size(), 1u);
  EXPECT_EQ(s.lost[0], "src:arm.L <-> dst:arm.L");
  EXPECT_FALSE(s.fullyRight());
  c.pairs[1] = {"one_to_one", {"armL"}, {"upperL"}};
  c.pairs[2] = {"one_to_void", {}, {}};
  s = scoreCorrespondence(l, c);
  EXPECT_TRUE(s.lost.empty());  // the tail, void, accepts nothing: no loss
  EXPECT_TRUE(s.fullyRight());
  // Seen from the target only: its right arm accepts the source's right arm, which also
  // accepts the left arm that is paired, so the source side does not count it.
  l.sourceGroups["arm.R"].accept = {"arm.R", "arm.L"};
  l.targetGroups["arm.R"].voidOk = true;
  c.pairs[4] = {"one_to_void", {"armR"}, {}};
  c.pairs.push_back({"one_to_void", {}, {"upperR"}});
  c.pairs.push_back({"one_to_void", {}, {"lowerR"}});
  l.sourceGroups["arm.R"].voidOk = true;
  s = scoreCorrespondence(l, c);
  ASSERT_EQ(s.lost.size(), 1u);
  EXPECT_EQ(s.lost[0], "dst:arm.R <-> src:arm.R");
}

TEST(CorrespondenceScore, UnknownBonesAndGroupsNameTheirKeyPath) {
  CorrespondenceLabels l = twoArms();
  Correspondence c;
  c.source.name = "a";
  c.pairs = {{"one_to_one", {"spine"}, {"torso"}}};
  try {
    checkLabelsMatch(l, c);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "hand.json");
    EXPECT_EQ(e.field(), "source_groups.arm.L.bones[0]") << e.what();
  }
  testing::TempDir dir;
  const std::string bad = dir.file("bad.json");
  testing::writeText(bad,
                     R"({"format": "charmix.correspondence-labels/1", "source": "a", "target": "b",
    "source_groups": {"g": {"bones": ["x"], "accept": ["nope"]}},
    "target_groups": {"h": {"bones": ["y"], "accept": ["g"]}}})");
  try {
    readCorrespondenceLabels(bad);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), bad);
    EXPECT_NE(std::string(e.what()).find("source_groups.g.accept[0]"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace charmix
