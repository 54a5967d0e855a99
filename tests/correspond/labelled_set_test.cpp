// The labelled set: per-pair accuracy with the default (decided) settings.
#include <gtest/gtest.h>

#include <cstdio>

#include "correspond/labelled_set.h"

namespace charmix::testing {

TEST(LabelledSet, PrintsPerPairTable) {
  auto set = loadLabelledSet();
  SetScore score = scoreSet(set, CostSettings{});
  std::printf("%-58s %9s %s\n", "pair", "bones", "fully right");
  for (size_t i = 0; i < set.size(); ++i) {
    const PairScore& p = score.perPair[i];
    std::printf("%-58s %4d/%-4d %s\n", set[i].file.c_str(), p.bonesRight, p.bones,
                p.fullyRight() ? "yes" : "NO");
    for (const std::string& w : p.wrong) std::printf("      %s\n", w.c_str());
  }
  std::printf("pairs fully right %d/%d (%.0f%%), bones %d/%d (%.1f%%)\n", score.pairsRight,
              score.pairs, 100 * score.pairAccuracy(), score.bonesRight, score.bones,
              100 * score.boneAccuracy());
  EXPECT_GE(set.size(), 12u);
  // Regression floor at the measured level (14/21, 1143/1179 bones = 96.9%). The issue's
  // target (90% of pairs fully right) is NOT met. One pair cannot be met by any
  // hierarchical correspondence: in cesium_man -> luanti_spider every CesiumMan torso
  // bone must pair with the spider's Body or abdomen (Body.001, Body.002; the groups are
  // 3 against 3, so none may go to void), yet the bone holding the neck (torso_joint_3)
  // can only pair with Body (the neck's partner must lie below its partner, and the
  // spider's head is not below the abdomen), and every other torso bone is its ancestor,
  // so its partner would have to be above Body. So 20/21 is the most the set allows.
  // Of the other six: fox -> horse and fox -> llama fail only on the fox's tail base
  // taking the Quaternius Back (labelled torso; its head lies behind the hind legs, where
  // the fox's tail starts) and on the fox's zero-length _rootJoint left void (joining it
  // to the pair below, absorbRootRuns, breaks the pose of that one-to-many pair);
  // mannequin -> horse only on the mannequin's chest taking the horse's Neck (both
  // second in a three-bone chain; the labelled answer skips the horse's Shoulders); the
  // spider -> mannequin abdomen takes the mannequin's head; in spider -> horse and fox ->
  // spider a leg and the spine or tail trade places. Explain.DISABLED_LabelledPairs
  // prints the wrong bones and the terms of each pair; Experiment.DISABLED_Settings
  // scores combined settings.
  EXPECT_GE(score.pairsRight, 14);
  EXPECT_GE(score.boneAccuracy(), 0.968);
}

}  // namespace charmix::testing

namespace charmix::testing {

// A void run under a fork that leads to a paired bone joins the pair below it: the
// knight's Hips (between Body, which also carries the legs, and Abdomen) goes with
// Abdomen against CesiumMan's torso_joint_2. Left void, it grew from nothing in the
// blend and the in-between split at the waist.
TEST(ChainGrouping, BridgeUnderAForkJoinsThePairBelow) {
  const RigFile& s = characterRig("cesium_man");
  const RigFile& d = characterRig("quaternius_knight");
  SkeletonCorrespondence m = correspondSkeletons(s.skeleton, s.height, d.skeleton, d.height, CostSettings{});
  auto names = [](const Skeleton& sk, const std::vector<int>& bones) {
    std::vector<std::string> out;
    for (int b : bones) out.push_back(sk.bones[b].name);
    return out;
  };
  bool found = false;
  for (const BonePair& p : m.pairs) {
    if (names(d.skeleton, p.target) == std::vector<std::string>{"Hips", "Abdomen"}) {
      found = true;
      EXPECT_EQ(names(s.skeleton, p.source), std::vector<std::string>{"Skeleton_torso_joint_2"});
    }
    EXPECT_FALSE(p.source.empty() && names(d.skeleton, p.target) == std::vector<std::string>{"Hips"});
  }
  EXPECT_TRUE(found);
}

}  // namespace charmix::testing

namespace charmix::testing {

// The Quaternius knight's IK feet and pole targets hang from its floor bone beside the
// body, as the llama's foot controls do from its own. Paired by position alone, the left
// pole target (in front of the knee) and the right foot take the llama's front feet;
// following their limbs (the legs pair with the hind legs) they may only take back feet.
TEST(Satellites, KnightFootControlsNeverTakeTheLlamasFrontFeet) {
  const RigFile& s = characterRig("quaternius_knight");
  const RigFile& d = characterRig("quaternius_llama");
  auto frontFeetTaken = [&](const CostSettings& c) {
    SkeletonCorrespondence m = correspondSkeletons(s.skeleton, s.height, d.skeleton, d.height, c);
    int taken = 0;
    for (const BonePair& p : m.pairs)
      for (int y : p.target)
        if (d.skeleton.bones[y].name.rfind("FrontFoot.", 0) == 0 && !p.source.empty()) ++taken;
    return taken;
  };
  EXPECT_EQ(frontFeetTaken(CostSettings{}), 0);
  CostSettings off;
  off.detachedRootsFollowLimbs = false;
  EXPECT_EQ(frontFeetTaken(off), 2);  // the failure the rule removes
}

}  // namespace charmix::testing
