// Lost limbs, the label-free check charmix-correspond warns with: exact on procedural
// characters, and against the labels' lost parts on the broad set.
#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <map>

#include "correspond/labelled_set.h"
#include "correspond/lost_limbs.h"
#include "correspond/test_skeletons.h"

namespace charmix::testing {
namespace {

/// Every bone of `a` paired with the bone of `b` that `partner` names (by default the one
/// of the same name); a bone of `a` whose partner is "" or missing, and every bone of `b`
/// left over, goes to void.
std::vector<BonePair> pairsByName(const Skeleton& a, const Skeleton& b,
                                  const std::function<std::string(const std::string&)>& partner) {
  std::vector<BonePair> pairs;
  std::vector<char> usedB(b.size(), 0);
  for (int i = 0; i < a.size(); ++i) {
    const int j = b.find(partner(a.bones[i].name));
    if (j >= 0) {
      pairs.push_back({{i}, {j}});
      usedB[j] = 1;
    } else {
      pairs.push_back({{i}, {}});
    }
  }
  for (int j = 0; j < b.size(); ++j)
    if (!usedB[j]) pairs.push_back({{}, {j}});
  return pairs;
}

/// Same names, except the bones whose names end in one of `voided` (void on both sides).
std::vector<BonePair> voiding(const Skeleton& a, const Skeleton& b,
                              const std::vector<std::string>& voided) {
  return pairsByName(a, b, [&](const std::string& n) {
    for (const std::string& v : voided)
      if (n.size() >= v.size() && n.compare(n.size() - v.size(), v.size(), v) == 0)
        return std::string();
    return n;
  });
}

/// `sk` without the subtree of `top`.
Skeleton without(const Skeleton& sk, const std::string& top) {
  SkeletonBuilder b;
  const int t = sk.find(top);
  for (int i = 0; i < sk.size(); ++i) {
    if (i == t || sk.isAncestor(t, i)) continue;
    const Bone& bone = sk.bones[i];
    b.bone(bone.name, bone.parent >= 0 ? sk.bones[bone.parent].name : "", bone.head, bone.tail,
           bone.partVertices);
  }
  return b.build();
}

/// lostLimbs and lostTips on `a` and `b` normalised by their own extents.
std::vector<std::pair<int, int>> limbs(const Skeleton& a, const Skeleton& b,
                                       const std::vector<BonePair>& pairs) {
  return lostLimbs(a, normaliseSkeleton(a, 0), b, normaliseSkeleton(b, 0), pairs);
}
std::vector<std::pair<int, int>> tips(const Skeleton& a, const Skeleton& b,
                                      const std::vector<BonePair>& pairs) {
  return lostTips(a, normaliseSkeleton(a, 0), b, normaliseSkeleton(b, 0), pairs);
}

}  // namespace

TEST(LostLimbs, ReportsALimbVoidOnBothSidesWithTheEditThatPairsIt) {
  const Skeleton a = biped(), b = biped();
  // The left arm (upper arm, forearm, hand) void on both sides.
  auto lost = limbs(a, b, voiding(a, b, {"arm.L", "hand.L"}));
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0], std::make_pair(a.find("upperarm.L"), b.find("upperarm.L")));
  // Both arms: each with the one on its side.
  lost = limbs(a, b, voiding(a, b, {"arm.L", "hand.L", "arm.R", "hand.R"}));
  ASSERT_EQ(lost.size(), 2u);
  for (auto [s, d] : lost) EXPECT_EQ(a.bones[s].name, b.bones[d].name);
}

TEST(LostLimbs, IgnoresALimbOnlyOneSideLosesLimbsOnOppositeSidesAndChainTips) {
  const Skeleton a = biped();
  // The other character has no left arm: losing it is no loss of the pair's.
  const Skeleton oneArm = without(a, "upperarm.L");
  EXPECT_TRUE(
      limbs(a, oneArm, pairsByName(a, oneArm, [](const std::string& n) { return n; }))
          .empty());
  // The left arm void on one side, the right on the other (the remaining arms swapped).
  const Skeleton b = biped();
  auto swapped = pairsByName(a, b, [](const std::string& n) {
    const bool arm = n.find("arm") != std::string::npos || n.find("hand") != std::string::npos;
    if (!arm) return n;
    if (n.back() == 'L') return std::string();
    return n.substr(0, n.size() - 1) + "L";
  });
  EXPECT_TRUE(limbs(a, b, swapped).empty());
  // A hand is a chain's tip, not a limb hanging from a fork.
  EXPECT_TRUE(limbs(a, b, voiding(a, b, {"hand.L"})).empty());
}

TEST(LostLimbs, ATailIsNoLossBesideAStubPointingForward) {
  // A tail (back and down from the pelvis) void against a void midline stub running
  // forward from the same place (the Quaternius Hips-Torso): they point apart, so losing
  // both loses no limb the other side could have kept.
  const Skeleton a = quadruped(true);
  SkeletonBuilder sb;
  const Skeleton q = quadruped(false);
  for (const Bone& bone : q.bones)
    sb.bone(bone.name, bone.parent >= 0 ? q.bones[bone.parent].name : "", bone.head, bone.tail,
            bone.partVertices);
  sb.bone("stub", "pelvis", {0, 1.1, -0.52}, {0, 1.1, -0.1}, 10, 0.1);
  const Skeleton b = sb.build();
  const auto pairs = voiding(a, b, {"tail1", "tail2", "tail3", "stub"});
  const CorrSkeleton s = normaliseSkeleton(a, 0), d = normaliseSkeleton(b, 0);
  EXPECT_TRUE(lostLimbs(a, s, b, d, pairs).empty());
  const auto together = lostLimbs(a, s, b, d, pairs, false);

  ASSERT_EQ(together.size(), 1u);
  EXPECT_EQ(together[0], std::make_pair(a.find("tail1"), b.find("stub")));
}

TEST(LostTips, PairsALeafWithTheHeadLeftVoidBeyondItsPartner) {
  // A one-bone neck against a two-bone neck, the head paired with the second neck bone
  // and the other head void: the edit is head -> head.
  Skeleton a = biped(1), b = biped(2);
  a.bones[a.find("head")].partVertices = b.bones[b.find("head")].partVertices = 100;
  auto pairs = pairsByName(a, b, [](const std::string& n) {
    return n == "head" ? std::string("neck2") : n;
  });
  auto found = tips(a, b, pairs);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0], std::make_pair(a.find("head"), b.find("head")));
  // A tip lighter than the bone it hangs below is no head.
  b.bones[b.find("head")].partVertices = 5;
  EXPECT_TRUE(tips(a, b, pairs).empty());
  // Nor one that is tiny beside the leaf (a pincer beside a head).
  b.bones[b.find("head")].partVertices = 20;
  a.bones[a.find("head")].partVertices = 2000;
  EXPECT_TRUE(tips(a, b, pairs).empty());
}

namespace {

/// A hub body whose head spoke runs neckbase (no part) -> head -> jaw (no part) -> pincer,
/// like the spider's NeckBase, Head, JawBase and Pincer, with hubQuadruped's legs.
Skeleton bridgedHead() {
  const Skeleton hub = hubQuadruped();
  SkeletonBuilder s;
  for (const Bone& b : hub.bones) {
    if (b.name == "shoulders" || b.name == "neck" || b.name == "head") continue;
    s.bone(b.name, b.parent >= 0 ? hub.bones[b.parent].name : "", b.head, b.tail, b.partVertices);
  }
  s.bone("neckbase", "body", {0, 1.05, 0.1}, {0, 1.2, 0.4}, 0)
      .bone("head", "neckbase", {0, 1.2, 0.4}, {0, 1.3, 0.7}, 100, 0.1)
      .bone("jaw", "head", {0, 1.3, 0.7}, {0, 1.25, 0.8}, 0)
      .bone("pincer", "jaw", {0, 1.25, 0.8}, {0, 1.2, 0.9}, 10);
  return s.build();
}

}  // namespace

TEST(HeadChains, AHeadOnAPartlessBoneMovesItsChainOneBoneDown) {
  const Skeleton a = bridgedHead();
  const Skeleton b = hubQuadruped();
  // Shifted up by one: neckbase -> shoulders, head -> neck, jaw -> head, pincer void.
  const std::map<std::string, std::string> shift = {
      {"neckbase", "shoulders"}, {"head", "neck"}, {"jaw", "head"}, {"pincer", ""}};
  auto shifted = [&](const std::string& n) { return shift.count(n) ? shift.at(n) : n; };
  auto chains = [&](const Skeleton& x, const Skeleton& y, const std::vector<BonePair>& pairs) {
    return shiftedHeadChains(x, normaliseSkeleton(x, 0), y, normaliseSkeleton(y, 0), pairs);
  };
  using P = std::pair<int, int>;
  auto found = chains(a, b, pairsByName(a, b, shifted));
  ASSERT_EQ(found.size(), 1u);
  // Head onto head, neckbase onto neck; the shoulders, atop the chain, are left alone.
  EXPECT_EQ(found[0], (std::vector<P>{{a.find("head"), b.find("head")},
                                      {a.find("neckbase"), b.find("neck")}}));
  // The other way round: the leaf is the source's.
  std::vector<BonePair> reversed = pairsByName(a, b, shifted);
  for (BonePair& p : reversed) std::swap(p.source, p.target);
  found = chains(b, a, reversed);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0], (std::vector<P>{{b.find("head"), a.find("head")},
                                      {b.find("neck"), a.find("neckbase")}}));
  // The walk stops where the pairs stop: neckbase void, only the head moves.
  auto noBase = pairsByName(
      a, b, [&](const std::string& n) { return n == "neckbase" ? std::string() : shifted(n); });
  found = chains(a, b, noBase);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0], (std::vector<P>{{a.find("head"), b.find("head")}}));
  // A jaw with a part of its own may hold the head; a part-less bone above it is no head.
  Skeleton solidJaw = a;
  solidJaw.bones[a.find("jaw")].partVertices = 10;
  EXPECT_TRUE(chains(solidJaw, b, pairsByName(a, b, shifted)).empty());
  Skeleton bareHead = a;
  bareHead.bones[a.find("head")].partVertices = 0;
  EXPECT_TRUE(chains(bareHead, b, pairsByName(a, b, shifted)).empty());
  // Head with head: nothing to move.
  EXPECT_TRUE(chains(a, b,
                     pairsByName(a, b,
                                 [](const std::string& n) {
                                   return n == "neckbase" ? std::string("neck") : n;
                                 }))
                  .empty());
}

TEST(HeadChains, TheSpidersHeadMeetsTheHorsesHead) {
  // Spider -> horse: the recursion gives the part-less NeckBase the horse's Shoulders
  // (labelled torso), the Head its Neck and the part-less JawBase.L its Head. The repair
  // moves the chain down: NeckBase -> Neck, Head -> Head, the Shoulders void.
  auto partnersIn = [](const CostSettings& c, const char* source, const char* target,
                       const char* bone) { return partnersOf(source, target, c, bone); };
  const CostSettings on;
  CostSettings off;
  off.repairHeadChains = false;
  EXPECT_EQ(partnersIn(off, "luanti_spider", "quaternius_horse", "NeckBase"), "Shoulders");
  EXPECT_EQ(partnersIn(off, "luanti_spider", "quaternius_horse", "JawBase.L"), "Head");
  EXPECT_EQ(partnersIn(on, "luanti_spider", "quaternius_horse", "NeckBase"), "Neck");
  EXPECT_EQ(partnersIn(on, "luanti_spider", "quaternius_horse", "Head"), "Head");
  EXPECT_EQ(partnersIn(on, "luanti_spider", "quaternius_horse", "JawBase.L"), "");
  EXPECT_EQ(partnersIn(on, "quaternius_horse", "luanti_spider", "Shoulders"), "");
  EXPECT_EQ(partnersIn(on, "quaternius_horse", "luanti_spider", "Neck"), "NeckBase");
  EXPECT_EQ(partnersIn(on, "quaternius_horse", "luanti_spider", "Head"), "Head");
}

TEST(LostHeads, TheHeadsAreForcedTogetherWhenOneIsLost) {
  const Skeleton a = biped(), b = hubQuadruped();
  const CorrSkeleton s = normaliseSkeleton(a, 0), d = normaliseSkeleton(b, 0);
  // The head: the heaviest midline leaf beyond the limb centre, not the body-side ends.
  ASSERT_EQ(headTip(a, s), a.find("head"));
  ASSERT_EQ(headTip(b, d), b.find("head"));
  Skeleton headless = a;  // a head without a part is no head; nor is a hand, off the midline
  headless.bones[a.find("head")].partVertices = 0;
  EXPECT_EQ(headTip(headless, normaliseSkeleton(headless, 0)), -1);
  // The biped's head on the quadruped's shoulders, the quadruped's head void.
  auto onShoulders = pairsByName(a, b, [](const std::string& n) {
    return n == "head" ? std::string("shoulders") : std::string();
  });
  using P = std::pair<int, int>;
  EXPECT_EQ(lostHeads(a, s, b, d, onShoulders), (std::vector<P>{{a.find("head"), b.find("head")}}));
  // Head with head, or both void: nothing to repair.
  auto together =
      pairsByName(a, b, [](const std::string& n) { return n == "head" ? n : std::string(); });
  EXPECT_TRUE(lostHeads(a, s, b, d, together).empty());
  auto neither = pairsByName(a, b, [](const std::string&) { return std::string(); });
  EXPECT_TRUE(lostHeads(a, s, b, d, neither).empty());
}

TEST(LostHeads, TheKayKitHeadMeetsTheCowsHead) {
  // KayKit knight -> cow: the knight's one-bone head takes the cow's Back (above the tail,
  // pointing up like a neck), the cow's Shoulders, Neck and Head go void; the repair
  // forces head -> Head, the Back and tail then void.
  CostSettings off = geometricCosts();
  off.repairLostHeads = false;
  EXPECT_EQ(partnersOf("kaykit_knight", "quaternius_cow", off, "head"), "Back");
  EXPECT_EQ(partnersOf("kaykit_knight", "quaternius_cow", geometricCosts(), "head"), "Head");
  EXPECT_EQ(partnersOf("quaternius_cow", "kaykit_knight", geometricCosts(), "Head"), "head");
  EXPECT_EQ(partnersOf("quaternius_cow", "kaykit_knight", geometricCosts(), "Back"), "");
  // The heads found: the cow's Head, the knight's head; none for the spider, whose head
  // has jaws below it and whose one midline leaf, the abdomen, lies behind its legs.
  auto head = [](const char* character) {
    const RigFile& r = characterRig(character);
    const int h = headTip(r.skeleton, normaliseSkeleton(r.skeleton, r.height));
    return h < 0 ? std::string("none") : r.skeleton.bones[h].name;
  };
  EXPECT_EQ(head("quaternius_cow"), "Head");
  EXPECT_EQ(head("kaykit_knight"), "head");
  EXPECT_EQ(head("luanti_spider"), "none");
}

TEST(Repairs, ThePartnerTheForcedForelegsDisplaceStaysVoid) {
  // Fox -> horse: by default the fox's Spine02, which holds its arms, pairs with the
  // horse's Shoulders (the neck base on the hub Body, beside the forelegs). The repair
  // forces the arms onto the forelegs, so Spine02 joins Body's pair; the Shoulders, its
  // old partner, stays void instead of moving down onto the fox's neck.
  auto partnersOfNeck = [](const CostSettings& c) {
    return partnersOf("fox", "quaternius_horse", c, "b_Neck_04");
  };
  CostSettings repair;
  repair.repairLostLimbs = repair.repairLostTips = true;
  EXPECT_EQ(partnersOfNeck(repair), "Neck");
  CostSettings moved = repair;
  moved.repairVoidsDisplacedPartners = false;
  // The Shoulders, bulkier than the Neck and Head below them, now also leave the neck's
  // pair by themselves (bulkySpokesLeavePairs); without either rule they top it.
  EXPECT_EQ(partnersOfNeck(moved), "Neck");
  moved.bulkySpokesLeavePairs = false;
  EXPECT_EQ(partnersOfNeck(moved), "Shoulders,Neck");
}

TEST(Repairs, ATipRepairHoldsTheLimbsItWouldMove) {
  // Robot -> llama: the robot's one-bone head takes the llama's Neck, the llama's Head
  // is left void beside it; the tip repair forces Head -> Head, and the re-solve would
  // drop the robot's left arm from the llama's foreleg. The arms are held where they
  // were and the head repair kept.
  auto partnersIn = [](const CostSettings& c, const char* bone) {
    return partnersOf("robot_expressive", "quaternius_llama", c, bone);
  };
  const CostSettings held = geometricCosts();
  EXPECT_EQ(partnersIn(held, "Head"), "Head");
  EXPECT_EQ(partnersIn(held, "Shoulder.L"), "FrontLeg.L");
  EXPECT_EQ(partnersIn(held, "Shoulder.R"), "FrontLeg.R");
  CostSettings refused = geometricCosts();
  refused.repairsPinOtherLimbs = false;
  EXPECT_EQ(partnersIn(refused, "Head"), "Neck");
}

// Without the repairs (which act on what this reports): the 25 broad-set pairs whose
// labels lose a part on both sides are all reported, one more is, and none of the 50
// fully right pairs. (17 before limb tops were placed from the limb centre: with it the
// biped's legs meet the hind legs, and more of the arms and forelegs are left void,
// which the repairs pair.)
TEST(LostLimbs, ReportsEveryLabelledLossOfTheBroadSetAndNoRightPair) {
  auto set = loadLabelledSet("labels_all");
  CostSettings plain = geometricCosts();
  plain.repairsOff();
  SetScore score = scoreSet(set, plain);
  int lossPairs = 0, reported = 0, extra = 0;
  for (size_t i = 0; i < set.size(); ++i) {
    const RigFile& s = characterRig(set[i].source);
    const RigFile& d = characterRig(set[i].target);
    SkeletonCorrespondence m =
        correspondSkeletons(s.skeleton, s.height, d.skeleton, d.height, plain);
    const auto lost = lostLimbs(s.skeleton, normaliseSkeleton(s.skeleton, s.height), d.skeleton,
                                normaliseSkeleton(d.skeleton, d.height), m.pairs);
    const PairScore& p = score.perPair[i];
    if (!p.lost.empty()) {
      ++lossPairs;
      reported += !lost.empty();
      EXPECT_FALSE(lost.empty()) << set[i].file << " loses " << p.lost[0];
    } else {
      extra += !lost.empty();
    }
    if (p.fullyRight()) {
      EXPECT_TRUE(lost.empty()) << set[i].file;
    }
    for (auto [a, b] : lost)
      std::printf("%-52s %s -> %s\n", set[i].file.c_str(), s.skeleton.bones[a].name.c_str(),
                  d.skeleton.bones[b].name.c_str());
  }
  std::printf("pairs with labelled losses %d, reported %d; reported without one %d\n", lossPairs,
              reported, extra);
  EXPECT_EQ(lossPairs, 25);
  EXPECT_EQ(reported, 25);
  EXPECT_EQ(extra, 1);
  EXPECT_EQ(score.pairsRight, 50);
}

}  // namespace charmix::testing
