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
  // Regression floor at the measured level (13/21, 1070/1179 bones). The target
  // (90% of pairs fully right) is NOT met: the four spider pairs and the four pairs of a
  // Quaternius quadruped (legs hung from Body, a separate Hips-Torso stub) with another
  // rig fail under every setting in decisions_test.cpp; Explain.DISABLED_LabelledPairs
  // prints the wrong bones and the terms of each pair.
  EXPECT_GE(score.pairsRight, 13);
  EXPECT_GE(score.boneAccuracy(), 0.905);
}

}  // namespace charmix::testing
