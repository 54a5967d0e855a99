// User edits (paper Fig. 5): forced pairs are kept and the rest is re-solved around them;
// bad edits are refused with a message naming the bone.
#include <gtest/gtest.h>

#include "core/errors.h"
#include "correspond/edit_constraints.h"
#include "correspond/labelled_set.h"
#include "correspond/skeleton_correspondence.h"
#include "correspond/test_skeletons.h"
#include "io/correspondence_edits.h"
#include "testkit/temp_dir.h"

namespace charmix::testing {
namespace {

CorrespondenceEdits edits(std::vector<std::pair<std::string, std::string>> pairs) {
  CorrespondenceEdits e;
  e.file = "edits.json";
  for (size_t i = 0; i < pairs.size(); ++i)
    e.pairs.push_back({pairs[i].first, pairs[i].second, "pairs[" + std::to_string(i) + "]"});
  return e;
}

int partnerOf(const SkeletonCorrespondence& m, int source) {
  for (const BonePair& p : m.pairs)
    for (int s : p.source)
      if (s == source) return p.target.size() == 1 ? p.target[0] : -1;
  return -2;
}

std::string refusal(const CorrespondenceEdits& e, const Skeleton& s, const Skeleton& d) {
  try {
    resolveEdits(e, s, d);
  } catch (const InputError& err) {
    return err.what();
  }
  return "";
}

TEST(Edits, ForcedSwapIsKeptAndTheRestFollowsTheHierarchy) {
  Skeleton a = biped(), b = biped();
  // Swap the arms: the forearms and hands must follow their upper arms.
  MatchConstraints c = resolveEdits(
      edits({{"upperarm.L", "upperarm.R"}, {"upperarm.R", "upperarm.L"}}), a, b);
  SkeletonCorrespondence m = correspondSkeletons(a, 0, b, 0, CostSettings{}, c);
  ASSERT_TRUE(m.feasible);
  EXPECT_EQ(partnerOf(m, a.find("upperarm.L")), b.find("upperarm.R"));
  EXPECT_EQ(partnerOf(m, a.find("upperarm.R")), b.find("upperarm.L"));
  EXPECT_EQ(partnerOf(m, a.find("forearm.L")), b.find("forearm.R"));
  EXPECT_EQ(partnerOf(m, a.find("hand.R")), b.find("hand.L"));
  EXPECT_EQ(partnerOf(m, a.find("head")), b.find("head"));  // untouched parts unchanged
}

TEST(Edits, ForcedVoidStaysVoid) {
  Skeleton a = quadruped(true), b = quadruped(true);
  MatchConstraints c = resolveEdits(edits({{"tail3", ""}}), a, b);
  SkeletonCorrespondence m = correspondSkeletons(a, 0, b, 0, CostSettings{}, c);
  EXPECT_EQ(partnerOf(m, a.find("tail3")), -1);
  EXPECT_EQ(partnerOf(m, a.find("tail1")), b.find("tail1"));
}

/// The bones of the pair holding `source`, as "a,b -> c,d" by name.
std::string pairOf(const SkeletonCorrespondence& m, const Skeleton& a, const Skeleton& b, const char* source) {
  for (const BonePair& p : m.pairs)
    for (int s : p.source)
      if (a.bones[s].name == source) return boneNames(a, p.source) + " -> " + boneNames(b, p.target);
  return "?";
}

// A two-bone arm against a leg with a short knuckle between its long bones (the fox's
// arm against a Quaternius foreleg): the arm's top forced onto the leg's, the forearm
// takes the shin and the knuckle between them, which would otherwise stay void with a
// forced pair above it (nothing joins a user's pair) and part the leg at t near the leg.
TEST(Edits, VoidBoneBelowAForcedPairJoinsThePairBelow) {
  Skeleton a = SkeletonBuilder()
                   .bone("body", "", {0, 1, 0}, {0, 1.5, 0}, 10, 0.2)
                   .bone("arm1", "body", {0.2, 1.4, 0}, {0.2, 1.0, 0})
                   .bone("arm2", "arm1", {0.2, 1.0, 0}, {0.2, 0.6, 0})
                   .bone("hand", "arm2", {0.2, 0.6, 0}, {0.2, 0.5, 0})
                   .build();
  Skeleton b = SkeletonBuilder()
                   .bone("body", "", {0, 1, 0}, {0, 1.5, 0}, 10, 0.2)
                   .bone("leg1", "body", {0.2, 1.4, 0}, {0.2, 1.0, 0})
                   .bone("knuckle", "leg1", {0.2, 1.0, 0}, {0.2, 0.95, 0})
                   .bone("leg2", "knuckle", {0.2, 0.95, 0}, {0.2, 0.55, 0})
                   .bone("hoof", "leg2", {0.2, 0.55, 0}, {0.2, 0.45, 0})
                   .build();
  SkeletonCorrespondence free = correspondSkeletons(a, 0, b, 0, CostSettings{});
  EXPECT_EQ(pairOf(free, a, b, "arm1"), "arm1 -> leg1,knuckle");
  EXPECT_EQ(pairOf(free, a, b, "arm2"), "arm2 -> leg2");
  MatchConstraints c = resolveEdits(edits({{"arm1", "leg1"}}), a, b);
  SkeletonCorrespondence m = correspondSkeletons(a, 0, b, 0, CostSettings{}, c);
  EXPECT_EQ(pairOf(m, a, b, "arm1"), "arm1 -> leg1");
  EXPECT_EQ(pairOf(m, a, b, "arm2"), "arm2 -> knuckle,leg2");
}

TEST(Edits, UnknownBoneIsRefusedByName) {
  Skeleton a = biped(), b = biped();
  std::string msg = refusal(edits({{"wing.L", "head"}}), a, b);
  EXPECT_NE(msg.find("edits.json"), std::string::npos) << msg;
  EXPECT_NE(msg.find("pairs[0].source"), std::string::npos) << msg;
  EXPECT_NE(msg.find("wing.L"), std::string::npos) << msg;
}

TEST(Edits, BoneUsedTwiceIsRefusedByName) {
  Skeleton a = biped(), b = biped();
  std::string msg = refusal(edits({{"head", "head"}, {"hand.L", "head"}}), a, b);
  EXPECT_NE(msg.find("pairs[1].target"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'head'"), std::string::npos) << msg;
}

TEST(Edits, PairsThatBreakTheHierarchyAreRefused) {
  Skeleton a = biped(), b = biped();
  // hips above head on the source side, but head above hips is impossible on the target.
  std::string msg = refusal(edits({{"hips", "head"}, {"head", "hips"}}), a, b);
  EXPECT_NE(msg.find("breaks the hierarchy"), std::string::npos) << msg;
  EXPECT_NE(msg.find("hips"), std::string::npos) << msg;
}

TEST(EditsFile, ReadsNamesNullAndRejectsUnknownKeys) {
  TempDir dir;
  writeText(dir.file("e.json"),
            R"({"format": "charmix.correspondence-edits/1",
                "pairs": [{"source": "a", "target": "b"}, {"source": "c", "target": null}]})");
  CorrespondenceEdits e = readCorrespondenceEdits(dir.file("e.json"));
  ASSERT_EQ(e.pairs.size(), 2u);
  EXPECT_EQ(e.pairs[1].source, "c");
  EXPECT_EQ(e.pairs[1].target, "");
  writeText(dir.file("bad.json"),
            R"({"format": "charmix.correspondence-edits/1", "pairs": [{"source": "a", "tagret": "b"}]})");
  try {
    readCorrespondenceEdits(dir.file("bad.json"));
    FAIL() << "accepted a misspelled key";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("tagret"), std::string::npos) << err.what();
  }
}

}  // namespace
}  // namespace charmix::testing
