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
  // Regression floor at the measured level (13/21, 1103/1179 bones = 93.6%). The issue's
  // target (90% of pairs fully right) is NOT met: the four spider pairs and the four
  // pairs of a Quaternius quadruped with another rig fail under every setting in
  // decisions_test.cpp. In the quadruped pairs a chain one bone longer on one side is
  // aligned from the top by the level term (the mannequin's chest and the fox's second
  // spine bone pair with the horse's Neck; the fox's tail base with the horse's Back);
  // in the spider pairs voiding a spider leg (about 2.4 heights long, α·L up to 17) costs
  // more than sending the biped's spine to a leg and the spider's head or abdomen to
  // void. Explain.DISABLED_LabelledPairs prints the wrong bones and the terms of each pair.
  EXPECT_GE(score.pairsRight, 13);
  EXPECT_GE(score.boneAccuracy(), 0.935);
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
