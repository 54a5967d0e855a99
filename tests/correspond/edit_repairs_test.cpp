// User edits as the remedy where the costs fail (paper Fig. 5): for every pair of the
// issue's labelled set that the stage without its repairs (--no-repair) gets wrong and that
// a hierarchical correspondence can get right, tests/data/edits holds a few forced pairs,
// in the --edit format, that make the re-solved correspondence fully right. With the
// repairs (the defaults) none of those pairs needs its edits.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <set>

#include "correspond/edit_constraints.h"
#include "correspond/labelled_set.h"
#include "io/correspondence_edits.h"

namespace charmix::testing {
namespace {

namespace fs = std::filesystem;

std::string editsPath(const LabelledPair& p) {
  return std::string(CHARMIX_TEST_DATA) + "/edits/" + p.file;
}

// The two pairs no hierarchical correspondence gets right (LabelledSet.PrintsPerPairTable
// gives the argument); no edit can help them.
const std::set<std::string> kUnsatisfiable = {"cesium_man__luanti_spider.json",
                                              "luanti_spider__kaykit_mannequin_medium.json"};

}  // namespace

TEST(EditRepairs, EveryFailingSatisfiablePairIsRightWithAFewEdits) {
  auto set = loadLabelledSet();
  CostSettings plain = geometricCosts();
  plain.repairsOff();
  SetScore automatic = scoreSet(set, plain), repaired0 = scoreSet(set, geometricCosts());
  int repaired = 0, edited = 0;
  size_t edits = 0;
  for (size_t i = 0; i < set.size(); ++i) {
    const LabelledPair& p = set[i];
    const bool hasEdits = fs::exists(editsPath(p));
    if (!hasEdits) {
      // Without edits the pair must be right on its own, or be one no edit can fix.
      EXPECT_TRUE(automatic.perPair[i].fullyRight() || kUnsatisfiable.count(p.file))
          << p.file << " fails and has no edits file";
      continue;
    }
    ++edited;
    EXPECT_FALSE(automatic.perPair[i].fullyRight())
        << p.file << " is right without edits: its edits file is stale";
    const RigFile& s = characterRig(p.source);
    const RigFile& d = characterRig(p.target);
    const CorrespondenceEdits e = readCorrespondenceEdits(editsPath(p));
    edits += e.pairs.size();
    EXPECT_LE(e.pairs.size(), 4u) << p.file << ": an edit file is a hint, not the answer";
    const MatchConstraints forced = resolveEdits(e, s.skeleton, d.skeleton);
    SkeletonCorrespondence m =
        correspondSkeletons(s.skeleton, s.height, d.skeleton, d.height, plain, forced);
    ASSERT_TRUE(m.feasible) << p.file;
    const PairScore score = scorePair(p, m);
    std::printf("%-50s %zu edits: %d/%d bones -> %d/%d%s\n", p.file.c_str(), e.pairs.size(),
                automatic.perPair[i].bonesRight, automatic.perPair[i].bones, score.bonesRight,
                score.bones, score.fullyRight() ? ", fully right" : "");
    for (const std::string& w : score.wrong) std::printf("      %s\n", w.c_str());
    for (const std::string& w : score.lost) std::printf("      lost %s\n", w.c_str());
    EXPECT_TRUE(score.fullyRight()) << p.file;
    repaired += score.fullyRight();
    // With the repairs: right on its own, and still right with its edits.
    EXPECT_TRUE(repaired0.perPair[i].fullyRight()) << p.file << " with repairs";
    SkeletonCorrespondence r =
        correspondSkeletons(s.skeleton, s.height, d.skeleton, d.height, geometricCosts(), forced);
    EXPECT_TRUE(scorePair(p, r).fullyRight()) << p.file << " with repairs and its edits";
  }
  std::printf("automatic %d/%zu; with %zu edits over %d pairs %d/%zu fully right\n",
              automatic.pairsRight, set.size(), edits, edited, automatic.pairsRight + repaired,
              set.size());
}

}  // namespace charmix::testing
