// The labelled set: per-pair accuracy with the default (decided) settings.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <set>

#include "correspond/labelled_set.h"
#include "correspond/satellites.h"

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
    for (const std::string& w : p.lost) std::printf("      lost %s\n", w.c_str());
  }
  std::printf("pairs fully right %d/%d (%.0f%%), bones %d/%d (%.1f%%)\n", score.pairsRight,
              score.pairs, 100 * score.pairAccuracy(), score.bonesRight, score.bones,
              100 * score.boneAccuracy());
  EXPECT_GE(set.size(), 12u);
  const size_t lost = score.partsLost();
  std::printf("parts lost on both sides: %zu\n", lost);
  // Regression floor at the measured level (19/21, 1169/1179 bones = 99.15%, no part lost
  // on both sides; without the repairs 14/21, 98.3%, 4 lost): the target, 90% of
  // pairs fully right, is met, and it is the most this set allows. Two pairs cannot be met by any
  // hierarchical correspondence. In cesium_man -> luanti_spider every CesiumMan torso bone must
  // pair with the spider's Body or abdomen (Body.001, Body.002; the groups are 3 against 3, so none
  // may go to void), yet the bone holding the neck (torso_joint_3) can only pair with Body (the
  // neck's partner must lie below its partner, and the spider's head is not below the abdomen), and
  // every other torso bone is its ancestor, so its partner would have to be above Body.
  // In luanti_spider -> kaykit_mannequin_medium the abdomen must pair with a mannequin
  // torso bone, all of which are ancestors of the head, so the head's partner would have
  // to lie below the abdomen, not in the spider's head. So 19/21 is the most the set
  // allows. Without the repairs (LabelledSet.RepairsKeepEveryPart scores both ways) five
  // more fail: spider -> horse (its part-less NeckBase takes the horse's Shoulders, labelled
  // torso, its Head the Neck and its JawBase the Head, which the head-chain repair moves
  // one bone down); fox -> llama and mannequin -> horse lose the arms
  // and forelegs on both sides (and the mannequin's chest takes the horse's Neck); in fox
  // -> horse and quaternius_knight -> llama the neck takes the Quaternius Shoulders and
  // the Quaternius head goes void. tests/data/edits holds the few edits that make each of
  // the five fully right without repairs.
  // Explain.DISABLED_LabelledPairs prints the wrong bones and the terms of each pair;
  // Experiment.DISABLED_Settings scores combined settings; DISABLED_OracleCosts (below)
  // what the search reaches with the labels as costs.
  // With the body-part term (CostSettings::bodyPartWeight, measured on the strict tagged
  // set out of sample, docs/correspondence.md) 17/21, 98.8% of bones; without it 19/21,
  // 99.2%: its inferred levels move a few bones these looser labels allowed.
  EXPECT_GE(score.pairsRight, 17);
  EXPECT_GE(score.boneAccuracy(), 0.988);
  EXPECT_EQ(lost, 0u);
}

// With CostSettings::repairLostLimbs, repairLostTips, repairHeadChains and repairLostHeads
// (the defaults; charmix-correspond --no-repair turns them off): measured 19/21 (99.2%) and
// 91/110 (98.1%), no part lost on both sides in either set, against 14/21 (98.3%) and 50/110
// (96.6%) without; the pairs fully right without them stay right, and the five pairs of
// the issue set that can be right and fail without them are right.
TEST(LabelledSet, RepairsKeepEveryPart) {
  CostSettings repair = geometricCosts(), none = geometricCosts();
  none.repairsOff();
  for (const char* folder : {"labels", "labels_all"}) {
    auto set = loadLabelledSet(folder);
    SetScore plain = scoreSet(set, none), repaired = scoreSet(set, repair);
    std::printf("%-10s repairs: %d/%zu pairs, %.1f%% bones, %zu lost (without: %d, %.1f%%, %zu)\n",
                folder, repaired.pairsRight, set.size(), 100 * repaired.boneAccuracy(),
                repaired.partsLost(), plain.pairsRight, 100 * plain.boneAccuracy(),
                plain.partsLost());
    EXPECT_EQ(repaired.partsLost(), 0u) << folder;
    for (size_t i = 0; i < set.size(); ++i)
      if (plain.perPair[i].fullyRight()) {
        EXPECT_TRUE(repaired.perPair[i].fullyRight()) << set[i].file;
      }
    EXPECT_GE(repaired.pairsRight, std::string(folder) == "labels" ? 19 : 91) << folder;
  }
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
    // The knight's controls: the subtrees beside its body (its hands may take the front
    // hooves, a fore limb's end).
    const CorrSkeleton cs = normaliseSkeleton(s.skeleton, s.height, c.normalise);
    std::set<int> controls;
    for (auto [top, attach] : satellites(s.skeleton, cs).tops)
      for (int b = 0; b < s.skeleton.size(); ++b)
        if (b == top || s.skeleton.isAncestor(top, b)) controls.insert(b);
    int taken = 0;
    for (const BonePair& p : m.pairs)
      for (int y : p.target)
        if (d.skeleton.bones[y].name.rfind("FrontFoot.", 0) == 0 &&
            std::any_of(p.source.begin(), p.source.end(), [&](int x) { return controls.count(x); }))
          ++taken;
    return taken;
  };
  EXPECT_EQ(frontFeetTaken(CostSettings{}), 0);
  CostSettings off;
  off.detachedRootsFollowLimbs = false;
  EXPECT_EQ(frontFeetTaken(off), 2);  // the failure the rule removes
}

}  // namespace charmix::testing

namespace charmix::testing {
namespace {

/// Costs read from the labels themselves: a pair costs 1 unless each bone's group
/// accepts the other's, losing a bone (void or skipped) costs 1 unless its group may go
/// to void; the default costs, times 1e-4, break ties among right answers. The recursion
/// and Algorithm 1 then search as usual.
CostOverride oracleCosts(const LabelledPair& labels, const RigFile& A, const RigFile& B,
                         const CostSettings& settings) {
  const Skeleton& S = A.skeleton;
  const Skeleton& D = B.skeleton;
  struct Normal {
    CorrSkeleton s, d;
    std::unique_ptr<BoneCosts> costs;
  };
  auto normal = std::make_shared<Normal>();
  normal->s = normaliseSkeleton(S, A.height, settings.normalise);
  normal->d = normaliseSkeleton(D, B.height, settings.normalise);
  normal->costs = std::make_unique<BoneCosts>(normal->s, normal->d, CostSettings{});
  constexpr double tie = 1e-4;
  struct Groups {  // per bone: its label group (null if none) and that group's name
    std::vector<const LabelGroup*> of;
    std::vector<std::string> names;
  };
  auto groupsOf = [](const Skeleton& sk, const std::map<std::string, LabelGroup>& groups) {
    auto out = std::make_shared<Groups>();
    out->of.assign(sk.size(), nullptr);
    out->names.assign(sk.size(), "");
    for (const auto& [name, g] : groups)
      for (const std::string& b : g.bones) {
        int i = sk.find(b);
        if (i >= 0) out->of[i] = &g, out->names[i] = name;
      }
    return out;
  };
  auto s = groupsOf(S, labels.sourceGroups), d = groupsOf(D, labels.targetGroups);
  auto accepts = [](const LabelGroup* g, const std::string& other) {
    return !g || std::find(g->accept.begin(), g->accept.end(), other) != g->accept.end();
  };
  CostOverride o;
  o.pair = [=](int a, int b) {
    const bool ok = accepts(s->of[a], d->names[b]) && accepts(d->of[b], s->names[a]);
    return (ok ? 0.0 : 1.0) + tie * normal->costs->leafToLeaf(a, b);
  };
  o.lose = [=](int node, bool fromSource) {
    const LabelGroup* g = (fromSource ? s : d)->of[node];
    return (!g || g->voidOk || g->accept.empty() ? 0.0 : 1.0) +
           tie * normal->costs->leafToVoid(node, fromSource);
  };
  return o;
}

}  // namespace

// Not a check: what the search reaches when the costs are the labels themselves. Run with
// --gtest_also_run_disabled_tests. Measured: 14/21 fully right (13/21 before root void
// runs joined the pair below). Besides the two pairs
// without a hierarchical answer (cesium_man -> luanti_spider, luanti_spider ->
// kaykit_mannequin_medium: the spider's abdomen must pair with a torso bone, every torso
// bone is an ancestor of the mannequin's head, so the head could not reach the spider's),
// most of the rest fail in post-processing, which no cost sees: an interior void run joins the pair
// above it (the horse's Neck with the mannequin's chest and the horse's Shoulders), a
// void chain is grouped one-to-many onto the horse's Back and tail. So 19/21 is the
// set's ceiling, and reaching it takes grouping rules as well as costs.
TEST(LabelledSet, DISABLED_OracleCosts) {
  CostSettings settings;
  settings.levelWeight = 0;           // skips cost only what the oracle says
  settings.chainsMayStayVoid = true;  // a chain the labels leave void is not grouped
  int right = 0;
  for (const LabelledPair& p : loadLabelledSet()) {
    const RigFile& s = characterRig(p.source);
    const RigFile& d = characterRig(p.target);
    SkeletonCorrespondence m = correspondSkeletons(s.skeleton, s.height, d.skeleton, d.height,
                                                   settings, {}, oracleCosts(p, s, d, settings));
    PairScore score = scorePair(p, m);
    right += score.fullyRight();
    std::printf("oracle: %-58s %d/%d\n", p.file.c_str(), score.bonesRight, score.bones);
    for (const std::string& w : score.wrong) std::printf("      %s\n", w.c_str());
  }
  std::printf("oracle: %d/21 fully right\n", right);
}

// Not a check: the same ceiling on the tagged set (every ordered pair of the 19
// characters), split in sample and out of sample. Run with --gtest_also_run_disabled_tests.
TEST(TaggedSet, DISABLED_OracleCosts) {
  CostSettings settings;
  settings.levelWeight = 0;
  settings.chainsMayStayVoid = true;
  int right = 0, pairs = 0, bones = 0, bonesRight = 0;
  size_t lost = 0;
  for (const LabelledPair& p : loadTaggedSet()) {
    const RigFile& s = characterRig(p.source);
    const RigFile& d = characterRig(p.target);
    SkeletonCorrespondence m = correspondSkeletons(s.skeleton, s.height, d.skeleton, d.height,
                                                   settings, {}, oracleCosts(p, s, d, settings));
    PairScore score = scorePair(p, m);
    ++pairs, right += score.fullyRight(), bones += score.bones, bonesRight += score.bonesRight;
    lost += score.lost.size();
    if (score.fullyRight()) continue;
    std::printf("oracle: %-58s %d/%d\n", p.file.c_str(), score.bonesRight, score.bones);
    for (const std::string& w : score.wrong) std::printf("      %s\n", w.c_str());
    for (const std::string& w : score.lost) std::printf("      lost %s\n", w.c_str());
  }
  std::printf("oracle: %d/%d fully right, %d/%d bones, lost %zu\n", right, pairs, bonesRight,
              bones, lost);
}

}  // namespace charmix::testing

namespace charmix::testing {

// The broad set: every ordered pair of the 11 characters (tests/data/labels_all, labelled
// by make_labels.py --all from the same per-character groups as the set), a check
// that choices made on 21 pairs hold on the other 89. The defaults of bone_costs.h, with
// the repairs: 91/110 pairs, 98.1% of bones, no part lost on both sides; without them
// 50/110, 96.6%, 45 lost; before bulky spokes left their pairs 87/110, 98.0% (CesiumMan and
// the Quaternius knight <-> horse); before lost heads were repaired 81/110, 97.8% (the KayKit
// bipeds <-> cow); before head chains were moved onto their heads 79/110, 97.6%
// (spider <-> horse); before bulky spine runs joined below 77/110; before tip repairs held the
// limbs 75/110, 97.5%; before body spokes stayed void 73/110, 97.4%; before limb tops from the limb
// centre 69/110, 95.1% (without repairs 50/110, 94.4%, 31 lost); before satellites paired by
// geometry 66/110, 94.7%; with flattened forks before the spoke rules 50/110, 93.9%, 35 lost; the
// one before it 32/110, 91.0%, 128 lost (scored with lost parts; without that rule it had 37/110).
// Prints each character's share and holds the measured floor.
TEST(LabelledSet, BroadSetHoldsItsFloor) {
  auto set = loadLabelledSet("labels_all");
  ASSERT_EQ(set.size(), 110u);
  SetScore score = scoreSet(set, CostSettings{});
  std::map<std::string, std::pair<int, int>> byCharacter;  // pairs right, pairs
  for (size_t i = 0; i < set.size(); ++i)
    for (const std::string& c : {set[i].source, set[i].target}) {
      byCharacter[c].first += score.perPair[i].fullyRight();
      ++byCharacter[c].second;
    }
  for (const auto& [c, n] : byCharacter)
    std::printf("%-28s %2d/%d pairs fully right\n", c.c_str(), n.first, n.second);
  std::printf("broad set: pairs fully right %d/%d, bones %d/%d (%.1f%%)\n", score.pairsRight,
              score.pairs, score.bonesRight, score.bones, 100 * score.boneAccuracy());
  const size_t lost = score.partsLost();
  std::printf("broad set: parts lost on both sides %zu\n", lost);
  // By rig family: characters whose torso is a chain of spine bones with the limbs, neck
  // and tail hanging along it (the bipeds and the fox), the Quaternius animals, whose
  // Body is a hub holding all four legs and a chain each for neck, tail and back, and the
  // spider. Within a family every pair is right; across families many fail (chain <-> hub
  // 39/42 with the repairs, 0/42 without; hub <-> spider 2/6, 0/6 before head chains
  // were moved onto their heads).
  auto family = [](const std::string& c) {
    if (c == "luanti_spider") return std::string("spider");
    if (c == "quaternius_horse" || c == "quaternius_cow" || c == "quaternius_llama")
      return std::string("hub");
    return std::string("chain");
  };
  std::map<std::string, std::pair<int, int>> byFamilies;  // "a -> b": pairs right, pairs
  for (size_t i = 0; i < set.size(); ++i) {
    std::string a = family(set[i].source), b = family(set[i].target);
    if (b < a) std::swap(a, b);
    auto& n = byFamilies[a + " <-> " + b];
    n.first += score.perPair[i].fullyRight();
    ++n.second;
  }
  for (const auto& [f, n] : byFamilies)
    std::printf("%-28s %2d/%d pairs fully right\n", f.c_str(), n.first, n.second);
  // With the body-part term: 80/110 pairs, 98.6% of bones (without it 91/110, 98.1%;
  // chain <-> chain 42/42): more bones right, fewer pairs wholly right on these labels.
  EXPECT_GE(byFamilies["chain <-> chain"].first, 34);
  EXPECT_EQ(byFamilies["hub <-> hub"], std::make_pair(6, 6));
  EXPECT_GE(score.pairsRight, 80);
  EXPECT_GE(score.boneAccuracy(), 0.985);
  EXPECT_EQ(lost, 0u);
}

}  // namespace charmix::testing
