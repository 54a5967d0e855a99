// Procedural skeletons whose correspondence is exact by construction, Algorithm 1 on the
// supplement's example, and invariance to units, placement and names.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "correspond/chain_grouping.h"
#include "correspond/labelled_set.h"
#include "correspond/satellites.h"
#include "correspond/skeleton_correspondence.h"
#include "correspond/test_skeletons.h"

namespace charmix::testing {
namespace {

/// Pairs as "kind: a,b -> c,d" strings, sorted, for exact comparison.
std::set<std::string> describe(const SkeletonCorrespondence& m, const Skeleton& s,
                               const Skeleton& d) {
  std::set<std::string> out;
  for (const BonePair& p : m.pairs) {
    std::string t;
    for (int x : p.source) t += (t.empty() ? "" : ",") + s.bones[x].name;
    t += " ->";
    for (int y : p.target) t += " " + d.bones[y].name;
    out.insert(t);
  }
  return out;
}

std::set<std::string> identity(const Skeleton& s) {
  std::set<std::string> out;
  for (const Bone& b : s.bones) out.insert(b.name + " -> " + b.name);
  return out;
}

SkeletonCorrespondence match(const Skeleton& s, const Skeleton& d, CostSettings c = {}) {
  return correspondSkeletons(s, 0, d, 0, c);
}

TEST(Procedural, SameSkeletonIsTheIdentity) {
  for (const Skeleton& sk : {biped(), quadruped(true), biped(2, true)})
    EXPECT_EQ(describe(match(sk, sk), sk, sk), identity(sk));
}

TEST(Procedural, SameTopologyDifferentProportionsIsTheIdentity) {
  Skeleton a = quadruped(true);
  Skeleton b = a;
  for (Bone& bone : b.bones) {  // a taller, longer animal of the same build
    bone.head = {bone.head.x * 1.2, bone.head.y * 1.4, bone.head.z * 0.8};
    bone.tail = {bone.tail.x * 1.2, bone.tail.y * 1.4, bone.tail.z * 0.8};
    bone.length = length(bone.tail - bone.head);
  }
  EXPECT_EQ(describe(match(a, b), a, b), identity(a));
}

TEST(Procedural, TailWithoutCounterpartGoesToVoid) {
  Skeleton a = quadruped(true), b = quadruped(false);
  std::set<std::string> expect = identity(b);
  for (const char* t : {"tail1", "tail2", "tail3"}) expect.insert(std::string(t) + " ->");
  EXPECT_EQ(describe(match(a, b), a, b), expect);
}

TEST(Procedural, LongerNeckBecomesOneToMany) {
  // A one-bone neck against a three-bone neck: head pairs with head and the neck with the
  // whole longer neck, both with the defaults (the two extra neck bones skipped, charged
  // once each) and with the per-leaf level term counting forks only.
  Skeleton a = biped(1), b = biped(3);
  std::set<std::string> expect;
  for (const Bone& bone : a.bones)
    if (bone.name != "neck1") expect.insert(bone.name + " -> " + bone.name);
  expect.insert("neck1 -> neck1 neck2 neck3");
  EXPECT_EQ(describe(match(a, b), a, b), expect);
  CostSettings forks;
  forks.levelRule = CostSettings::LevelRule::Absolute;
  forks.normalise.levelCountsForks = true;
  EXPECT_EQ(describe(match(a, b, forks), a, b), expect);
}

TEST(Procedural, ForestRootsArePairedUnderTheVirtualRoot) {
  Skeleton a = biped(1, true), b = biped(1, true);
  auto m = describe(match(a, b), a, b);
  EXPECT_TRUE(m.count("footIK.L -> footIK.L"));
  EXPECT_TRUE(m.count("footIK.R -> footIK.R"));
  Skeleton c = biped(1, false);
  std::set<std::string> expect = identity(c);
  expect.insert("footIK.L ->");
  expect.insert("footIK.R ->");
  EXPECT_EQ(describe(match(a, c), a, c), expect);
}

TEST(Procedural, BipedLegsMatchQuadrupedHindLegs) {
  // Hips to pelvis, the biped's longer spine to the quadruped's, legs to hind legs and,
  // by their body parts, arms to forelegs and hands to fore feet.
  Skeleton a = biped(1), b = quadruped(false);
  auto m = describe(match(a, b), a, b);
  for (const char* p : {"hips -> pelvis", "spine,chest -> spine", "thigh.L -> backleg.L",
                        "shin.L -> backshin.L", "foot.L -> backfoot.L", "thigh.R -> backleg.R",
                        "shin.R -> backshin.R", "foot.R -> backfoot.R", "upperarm.L -> frontleg.L",
                        "forearm.L -> frontshin.L", "hand.L -> frontfoot.L",
                        "upperarm.R -> frontleg.R", "forearm.R -> frontshin.R",
                        "hand.R -> frontfoot.R"})
    EXPECT_TRUE(m.count(p)) << p << "\n" << ::testing::PrintToString(m);
  // Without the body-part term the arms go to void.
  CostSettings off;
  off.bodyPartWeight = 0;
  EXPECT_FALSE(describe(match(a, b, off), a, b).count("upperarm.L -> frontleg.L"));
}

TEST(Procedural, SatellitesPairOnlyAlongTheirLimbs) {
  // The biped's IK controls sit far in front of its feet, nearer (in normalised space)
  // to the quadruped's front-foot controls than to its back-foot ones. The biped's legs
  // pair with the hind legs, so its foot controls may pair with back-foot controls or
  // go to void, never with front-foot ones.
  SkeletonBuilder bb = builderFrom(biped(1));
  for (int side : {1, -1})
    bb.bone(std::string("footIK") + (side > 0 ? ".L" : ".R"), "", {0.1 * side, 0, 1.0},
            {0.1 * side, 0, 1.1}, 0);
  Skeleton a = bb.build();
  SkeletonBuilder qb = builderFrom(quadruped(false));
  for (int side : {1, -1}) {
    std::string k = side > 0 ? ".L" : ".R";
    qb.bone("frontIK" + k, "", {0.15 * side, 0, 0.6}, {0.15 * side, 0, 0.7}, 0)
        .bone("backIK" + k, "", {0.15 * side, 0, -0.4}, {0.15 * side, 0, -0.3}, 0);
  }
  Skeleton b = qb.build();
  auto m = describe(match(a, b), a, b);
  for (const char* p : {"foot.L -> backfoot.L", "foot.R -> backfoot.R"}) EXPECT_TRUE(m.count(p)) << p;
  for (const char* p : {"footIK.L -> frontIK.L", "footIK.R -> frontIK.R", "footIK.L -> frontIK.R",
                        "footIK.R -> frontIK.L"})
    EXPECT_FALSE(m.count(p)) << p;
  // Without the rule the nearest controls pair: the test above can fail.
  CostSettings off;
  off.detachedRootsFollowLimbs = false;
  auto loose = describe(match(a, b, off), a, b);
  EXPECT_TRUE(loose.count("footIK.L -> frontIK.L") || loose.count("footIK.R -> frontIK.R"));
}

TEST(Procedural, BareSatellitesDoNotTakeSolidOnes) {
  // The biped's pole targets (no part of their own) sit in front of its knees; the
  // quadruped's hooves are satellites with parts, below its hind legs, the limbs the
  // biped's legs pair with. A pole target may pair with a bare control or go to void,
  // never with a hoof, whose part would shrink to nothing beside its leg.
  SkeletonBuilder bb = builderFrom(biped(1));
  for (int side : {1, -1})
    bb.bone(std::string("pole") + (side > 0 ? ".L" : ".R"), "", {0.1 * side, 0.1, 0.2},
            {0.1 * side, 0.1, 0.3}, 0);
  Skeleton a = bb.build();
  SkeletonBuilder qb = builderFrom(quadruped(false));
  for (int side : {1, -1})
    qb.bone(std::string("hoof") + (side > 0 ? ".L" : ".R"), "", {0.15 * side, 0, -0.5},
            {0.15 * side, 0, -0.4}, 10, 0.05);
  Skeleton b = qb.build();
  auto m = describe(match(a, b), a, b);
  for (const char* p : {"thigh.L -> backleg.L", "thigh.R -> backleg.R"})
    EXPECT_TRUE(m.count(p)) << p;
  for (const char* p :
       {"pole.L -> hoof.L", "pole.R -> hoof.R", "pole.L -> hoof.R", "pole.R -> hoof.L"})
    EXPECT_FALSE(m.count(p)) << p;
  // Without the rule they pair: the test above can fail.
  CostSettings off;
  off.satellitesPairByGeometry = false;
  auto loose = describe(match(a, b, off), a, b);
  EXPECT_TRUE(loose.count("pole.L -> hoof.L") && loose.count("pole.R -> hoof.R"));
}

TEST(Procedural, LegsMeetHindLegsWhereverTheBodyRootSits) {
  // A hub quadruped (the Quaternius animals): every leg hangs from one body bone whose
  // head lies midway between forelegs and hind legs. A biped whose pelvis joint sits
  // level with its hip joints: from the body root its legs lie on neither side along
  // the body, its arms above. From the middle of the limb tops the legs lie below the
  // arms as hind legs lie behind forelegs.
  Skeleton b = hubQuadruped(), a = lowPelvisBiped();
  auto m = describe(match(a, b), a, b);
  for (const char* pair : {"thigh.L -> backleg.L", "thigh.R -> backleg.R",
                           "upperarm.L -> frontleg.L", "upperarm.R -> frontleg.R"})
    EXPECT_TRUE(m.count(pair)) << pair;
  CostSettings off;
  off.limbTopsFromLimbCentre = false;
  off.bodyPartWeight = 0;  // the rule on its own: the body parts alone also pair them
  auto root = describe(match(a, b, off), a, b);
  // Measured from the body root both characters' legs go to void (as measured: the
  // thighs and the hind legs void, the shins with them).
  EXPECT_FALSE(root.count("thigh.L -> backleg.L") || root.count("thigh.R -> backleg.R"));
}

TEST(Procedural, AThinHubSpokeStaysWithTheBodyNotTheNeck) {
  // The hub's shoulders spoke (body -> shoulders -> neck -> head) is long and thinner
  // than its neck, as the cow's is. Against a biped with a short one-bone neck the
  // recursion skips it (neck with neck, head with head); it then stays void (part of
  // the body, which the labels call torso) rather than topping the neck's pair.
  Skeleton a = lowPelvisBiped(0.06), b = hubQuadruped(0.04, 0.1, 0.3);
  EXPECT_EQ(partnersOf(match(a, b), a, b, "shoulders", false), "");
  EXPECT_EQ(partnersOf(match(a, b), a, b, "neck", false), "neck");
  CostSettings off;
  off.bodySpokesStayVoid = false;
  EXPECT_EQ(partnersOf(match(a, b, off), a, b, "shoulders", false), "neck");  // can fail
}

TEST(Grouping, ABulkySpineBoneAboveTheArmsJoinsThePairBelow) {
  // CesiumMan -> llama: the recursion skips CesiumMan's torso_joint_2, which is bulkier
  // than torso_joint_3 below it. torso_joint_3 holds the neck and the arms, so the run
  // is spine, not a neck base: it joins torso_joint_3's pair instead of staying void.
  auto partnersOfSpine = [](const CostSettings& c) {
    return partnersOf("cesium_man", "quaternius_llama", c, "Skeleton_torso_joint_2");
  };
  EXPECT_EQ(partnersOfSpine(CostSettings{}), "Body");
  CostSettings off;
  off.spineRunsJoinBelow = false;
  off.bodyPartWeight = 0;  // the rules on their own
  // Since the thighs no longer take the llama's IK feet, the spine joins Body anyway
  // (torso_joint_1 with it); with the thighs on the feet, the rule decides.
  EXPECT_EQ(partnersOfSpine(off), "Body");
  off.limbTopsNotSatellites = false;
  EXPECT_EQ(partnersOfSpine(off), "");  // void: the test can fail
}

TEST(Satellites, CesiumMansThighsTakeTheHindLegsNotTheIKFeet) {
  auto partnersIn = [](const CostSettings& c, const char* target, const char* bone) {
    return partnersOf("cesium_man", target, c, bone);
  };
  CostSettings off;
  off.limbTopsNotSatellites = false;
  off.bodyPartWeight = 0;  // the rule on its own
  for (const char* target : {"quaternius_horse", "quaternius_llama"}) {
    EXPECT_EQ(partnersIn(off, target, "leg_joint_L_1"), "BackFoot.L") << target;
    // The thigh takes the top of the hind leg (the part-less BackLeg, with the upper leg
    // where the body parts group them), never the foot.
    for (const char* thigh : {"leg_joint_L_1", "leg_joint_R_1"}) {
      const std::string p = partnersIn(CostSettings{}, target, thigh);
      EXPECT_EQ(p.rfind("BackLeg.", 0), 0u) << target << " " << thigh << ": " << p;
      EXPECT_EQ(p.find("Foot"), std::string::npos) << target << " " << thigh << ": " << p;
    }
  }
}

TEST(Grouping, ABulkySpokePairedWithANeckLeavesThePairToTheRunBelow) {
  // The recursion pairs a one-bone neck with the hub's shoulders, bulkier than the neck
  // and head below together, and the void neck below would join that pair. The shoulders
  // are body: the neck takes their place and they stay void.
  SkeletonBuilder sb;
  sb.bone("chest", "", {0, 1.0, 0}, {0, 1.3, 0}, 10, 0.2)
      .bone("neck", "chest", {0, 1.3, 0}, {0, 1.45, 0}, 10, 0.05)
      .bone("head", "neck", {0, 1.45, 0}, {0, 1.7, 0}, 10, 0.1);
  const Skeleton a = sb.build(), bulky = hubQuadruped(), thin = hubQuadruped(0.02);
  const CorrSkeleton cs = normaliseSkeleton(a, 0);
  // The names the neck pairs with, neck with shoulders and head with head to begin with.
  auto neckPair = [&](const Skeleton& b, bool rule) {
    const CorrSkeleton cd = normaliseSkeleton(b, 0);
    EXPECT_EQ(cd.bodyRoot, b.find("body"));
    ChainGroupingOptions o;
    o.bulkySpokesLeavePairs = rule;
    auto pairs = groupVoidChains(
        cs, cd,
        {{a.find("chest"), b.find("body")},
         {a.find("neck"), b.find("shoulders")},
         {a.find("head"), b.find("head")}},
        {0.0, 0.0, 0.0}, [](int, int) { return 0.0; }, {}, {}, o);
    std::string names;
    for (const BonePair& p : pairs)
      if (p.source == std::vector<int>{a.find("neck")})
        for (int t : p.target) names += (names.empty() ? "" : ",") + b.bones[t].name;
    return names;
  };
  EXPECT_EQ(neckPair(bulky, true), "neck");
  EXPECT_EQ(neckPair(bulky, false), "shoulders,neck");
  // Thin shoulders are no body: they keep the pair and the neck joins it.
  EXPECT_EQ(neckPair(thin, true), "shoulders,neck");
}

TEST(Grouping, CesiumMansNeckMeetsTheHorsesNeckNotItsShoulders) {
  auto partnersOfNeck = [](const CostSettings& c) {
    return partnersOf("cesium_man", "quaternius_horse", c, "Skeleton_neck_joint_1");
  };
  EXPECT_EQ(partnersOfNeck(CostSettings{}), "Neck");
  CostSettings off;
  off.bulkySpokesLeavePairs = false;
  EXPECT_EQ(partnersOfNeck(off), "Shoulders,Neck");
}

TEST(AlgorithmOne, SupplementExampleGivesLeadingOneToOneThenOneToMany) {
  // Supplement §1.5: src_chain [3, 4, 5, 6] and tgt_chain [2, 8] under a 1-to-1 root pair
  // give (3, 2) and ([4, 5, 6], 8).
  SkeletonBuilder s, d;
  s.bone("r", "", {0, 0, 0}, {0, 1, 0})
      .bone("s3", "r", {0, 1, 0}, {0, 2, 0})
      .bone("s4", "s3", {0, 2, 0}, {0, 3, 0})
      .bone("s5", "s4", {0, 3, 0}, {0, 4, 0})
      .bone("s6", "s5", {0, 4, 0}, {0, 5, 0});
  d.bone("r", "", {0, 0, 0}, {0, 1, 0})
      .bone("t2", "r", {0, 1, 0}, {0, 3, 0})
      .bone("t8", "t2", {0, 3, 0}, {0, 5, 0});
  CorrSkeleton cs = normaliseSkeleton(s.build(), 5), cd = normaliseSkeleton(d.build(), 5);
  auto pairs = groupVoidChains(cs, cd, {{0, 0}}, {0.0}, [](int, int) { return 0.0; }, {}, {});
  ASSERT_EQ(pairs.size(), 3u);
  EXPECT_EQ(pairs[0].source, std::vector<int>{0});
  EXPECT_EQ(pairs[1].source, std::vector<int>{1});
  EXPECT_EQ(pairs[1].target, std::vector<int>{1});
  EXPECT_EQ(pairs[2].source, (std::vector<int>{2, 3, 4}));
  EXPECT_EQ(pairs[2].target, std::vector<int>{2});
}

// Pairs as bone-index lists (names may differ between the compared runs).
std::vector<std::pair<std::vector<int>, std::vector<int>>> indices(const SkeletonCorrespondence& m) {
  std::vector<std::pair<std::vector<int>, std::vector<int>>> v;
  for (const BonePair& p : m.pairs) v.push_back({p.source, p.target});
  std::sort(v.begin(), v.end());
  return v;
}

class Invariance : public ::testing::TestWithParam<std::pair<const char*, const char*>> {};

TEST_P(Invariance, ScaleTranslationAndNamesDoNotChangeTheResult) {
  const RigFile& s = characterRig(GetParam().first);
  const RigFile& d = characterRig(GetParam().second);
  CostSettings c;
  auto base = indices(correspondSkeletons(s.skeleton, s.height, d.skeleton, d.height, c));
  EXPECT_EQ(base, indices(correspondSkeletons(scaled(s.skeleton, 100), s.height * 100,
                                              d.skeleton, d.height, c)));
  EXPECT_EQ(base, indices(correspondSkeletons(s.skeleton, s.height,
                                              scaled(d.skeleton, 0.01), d.height * 0.01, c)));
  EXPECT_EQ(base, indices(correspondSkeletons(translated(s.skeleton, {10, -5, 3}), s.height,
                                              d.skeleton, d.height, c)));
  EXPECT_EQ(base, indices(correspondSkeletons(renamed(s.skeleton, "bone_"), s.height,
                                              renamed(d.skeleton, "x"), d.height, c)));
}

INSTANTIATE_TEST_SUITE_P(RealPairs, Invariance,
                         ::testing::Values(std::make_pair("fox", "cesium_man"),
                                           std::make_pair("luanti_spider", "quaternius_horse"),
                                           std::make_pair("robot_expressive", "kaykit_knight")));

TEST(Coverage, EveryBoneOfEveryLabelledPairIsInExactlyOnePair) {
  for (const LabelledPair& p : loadLabelledSet()) {
    const RigFile& s = characterRig(p.source);
    const RigFile& d = characterRig(p.target);
    SkeletonCorrespondence m =
        correspondSkeletons(s.skeleton, s.height, d.skeleton, d.height, CostSettings{});
    std::vector<int> cs(s.skeleton.size(), 0), cd(d.skeleton.size(), 0);
    for (const BonePair& bp : m.pairs) {
      EXPECT_FALSE(bp.source.empty() && bp.target.empty());
      EXPECT_FALSE(bp.source.size() > 1 && bp.target.size() > 1) << p.file;
      for (int x : bp.source) ++cs[x];
      for (int y : bp.target) ++cd[y];
    }
    for (int c : cs) EXPECT_EQ(c, 1) << p.file;
    for (int c : cd) EXPECT_EQ(c, 1) << p.file;
  }
}

// Every correspondence of the broad set (all 110 ordered pairs of the bundled characters)
// respects both hierarchies, after Algorithm 1 and the run absorption too, except the
// pairs of satellites (IK feet beside the body) with the part their limb meets, which
// cross it on purpose (CostSettings::satellitesMeetTheirParts): without those pairs, none.
TEST(Coverage, EveryBroadSetCorrespondenceRespectsBothHierarchies) {
  int crossing = 0;
  for (const LabelledPair& p : loadLabelledSet("labels_all")) {
    const RigFile& s = characterRig(p.source);
    const RigFile& d = characterRig(p.target);
    SkeletonCorrespondence m =
        correspondSkeletons(s.skeleton, s.height, d.skeleton, d.height, CostSettings{});
    auto tops = [](const RigFile& r) {
      std::set<int> out;
      for (auto [top, attach] : satellites(r.skeleton, normaliseSkeleton(r.skeleton, r.height)).tops)
        out.insert(top);
      return out;
    };
    const std::set<int> ts = tops(s), td = tops(d);
    std::vector<BonePair> kept;
    for (const BonePair& q : m.pairs) {
      const bool satellite = (q.source.size() == 1 && ts.count(q.source[0]) && !q.target.empty()) ||
                             (q.target.size() == 1 && td.count(q.target[0]) && !q.source.empty());
      crossing += satellite;
      if (!satellite) kept.push_back(q);
    }
    EXPECT_EQ(hierarchyBreak(s.skeleton, d.skeleton, kept), "") << p.file;
  }
  std::printf("pairs holding a satellite: %d\n", crossing);
  EXPECT_GT(crossing, 0);
  CostSettings off;
  off.satellitesMeetTheirParts = false;
  for (const LabelledPair& p : loadLabelledSet("labels_all")) {
    const RigFile& s = characterRig(p.source);
    const RigFile& d = characterRig(p.target);
    SkeletonCorrespondence m =
        correspondSkeletons(s.skeleton, s.height, d.skeleton, d.height, off);
    EXPECT_EQ(hierarchyBreak(s.skeleton, d.skeleton, m.pairs), "") << p.file;
  }
}

// The check itself: a limb that hangs from a chain on one side and beside it on the other.
TEST(Coverage, HierarchyBreakNamesTheLimbThatHangsInTwoPlaces) {
  Skeleton a, b;  // a: root -> spine -> arm; b: root -> {spine, arm}
  auto add = [](Skeleton& sk, const char* name, int parent) {
    Bone bone;
    bone.name = name;
    bone.parent = parent;
    sk.bones.push_back(bone);
    if (parent >= 0) sk.bones[parent].children.push_back(int(sk.bones.size()) - 1);
  };
  add(a, "root", -1), add(a, "spine", 0), add(a, "arm", 1);
  add(b, "root", -1), add(b, "spine", 0), add(b, "arm", 0);
  std::vector<BonePair> pairs = {{{0}, {0}}, {{1}, {1}}, {{2}, {2}}};
  EXPECT_EQ(hierarchyBreak(a, b, pairs), "arm -> arm lies below spine on the source side but not below spine on the target side");
  pairs = {{{0, 1}, {0}}, {{2}, {2}}, {{}, {1}}};  // the spine joins the root's pair
  EXPECT_EQ(hierarchyBreak(a, b, pairs), "");
}

TEST(LabelledSet, SameTopologyPairsAreTheIdentity) {
  int checked = 0;
  for (const LabelledPair& p : loadLabelledSet()) {
    if (!p.identity) continue;
    const RigFile& s = characterRig(p.source);
    const RigFile& d = characterRig(p.target);
    SkeletonCorrespondence m =
        correspondSkeletons(s.skeleton, s.height, d.skeleton, d.height, CostSettings{});
    EXPECT_EQ(describe(m, s.skeleton, d.skeleton), identity(s.skeleton)) << p.file;
    ++checked;
  }
  EXPECT_GE(checked, 4);
}

}  // namespace
}  // namespace charmix::testing

namespace charmix::testing {
namespace {

/// quadruped(false) with a bulky rump bone on the pelvis pointing up, where
/// quadruped(true) has its tail (back and down): a midline spoke each, pointing apart.
Skeleton quadrupedWithRump(double radius) {
  Skeleton q = quadruped(false);
  SkeletonBuilder s;
  for (const Bone& b : q.bones)
    s.bone(b.name, b.parent >= 0 ? q.bones[b.parent].name : "", b.head, b.tail, b.partVertices,
           b.part.empty() ? 0.02 : b.part.max.x);
  s.bone("rump", "pelvis", {0, 1.05, -0.55}, {0, 1.35, -0.6}, 10, radius);
  return s.build();
}

}  // namespace

TEST(Spokes, TheBodyRootsPayNoDirectionTerm) {
  // A quadruped's pelvis (along the body) and a biped's hips (up), each the body root
  // under a floor bone that also holds an IK root, so both hang from a fork on the
  // midline: pelvis bones point any way, and the term leaves them alone.
  auto onFloor = [](const Skeleton& sk) {
    SkeletonBuilder s;
    s.bone("floor", "", {0, 0, 0}, {0, 0.05, 0}, 0)
        .bone("ik", "floor", {0.3, 0, 0}, {0.3, 0, 0.1}, 0);
    for (const Bone& b : sk.bones)
      s.bone(b.name, b.parent >= 0 ? sk.bones[b.parent].name : "floor", b.head, b.tail,
             b.partVertices, b.part.empty() ? 0.02 : b.part.max.x);
    return s.build();
  };
  const Skeleton a = onFloor(quadruped(true)), b = onFloor(biped());
  const CorrSkeleton s = normaliseSkeleton(a, 0), d = normaliseSkeleton(b, 0);
  ASSERT_EQ(s.bodyRoot, a.find("pelvis"));
  ASSERT_EQ(d.bodyRoot, b.find("hips"));
  ASSERT_TRUE(s.hangsFromFork(s.bodyRoot) && d.hangsFromFork(d.bodyRoot));
  CostSettings on, off;
  off.midlineSpokeDirectionWeight = 0;
  EXPECT_DOUBLE_EQ(BoneCosts(s, d, on).branchToBranch(s.bodyRoot, d.bodyRoot),
                   BoneCosts(s, d, off).branchToBranch(s.bodyRoot, d.bodyRoot));
  // Their first spine bones are spokes and pay it (the spine runs forward, the biped's up).
  const int spineA = a.find("spine"), spineB = b.find("spine");
  EXPECT_GT(BoneCosts(s, d, on).branchToBranch(spineA, spineB) -
                BoneCosts(s, d, off).branchToBranch(spineA, spineB),
            0.5);
}

TEST(Spokes, ATailAndARumpBonePointingUpStayVoid) {
  // The tail runs back and down from the pelvis, the rump bone up from the same place:
  // by head, length and octant they are a fair pair, by direction none.
  const Skeleton a = quadruped(true), b = quadrupedWithRump(0.1);
  const std::set<std::string> apart = {"tail1 ->", "tail2 ->", "tail3 ->", " -> rump"};
  auto tailPairs = [&](const CostSettings& c) {
    std::set<std::string> out;
    for (const std::string& p : describe(match(a, b, c), a, b))
      if (p.find("tail") != std::string::npos || p.find("rump") != std::string::npos) out.insert(p);
    return out;
  };
  EXPECT_EQ(tailPairs(CostSettings{}), apart);
  // Without the direction term the recursion pairs them.
  CostSettings noTerm;
  noTerm.midlineSpokeDirectionWeight = 0;
  EXPECT_EQ(tailPairs(noTerm), (std::set<std::string>{"tail1 -> rump", "tail2 ->", "tail3 ->"}));
  // The recursion leaves both void either way, but Algorithm 1 pairs every void chain
  // under a pair unless opposed spokes stay apart.
  CostSettings together;
  together.opposedSpokesStayApart = false;
  EXPECT_EQ(tailPairs(together), (std::set<std::string>{"tail1,tail2,tail3 -> rump"}));
}

TEST(Spokes, TheDirectionTermIsOneMinusTheCosineOfTheWorldDirections) {
  const Skeleton a = quadruped(true), b = quadrupedWithRump(0.1);
  const CorrSkeleton s = normaliseSkeleton(a, 0), d = normaliseSkeleton(b, 0);
  CostSettings on, off;
  off.midlineSpokeDirectionWeight = 0;
  const int tail = a.find("tail1"), rump = b.find("rump");
  const double cosine = dot(normalize(Vec3{0, -0.1, -0.25}), normalize(Vec3{0, 0.3, -0.05}));
  EXPECT_NEAR(BoneCosts(s, d, on).branchToBranch(tail, rump) -
                  BoneCosts(s, d, off).branchToBranch(tail, rump),
              1.75 * (1 - cosine), 1e-9);
  // Not off the midline.
  const int legA = a.find("backleg.L"), legB = b.find("backleg.L");
  EXPECT_DOUBLE_EQ(BoneCosts(s, d, on).leafToLeaf(legA, legB),
                   BoneCosts(s, d, off).leafToLeaf(legA, legB));
}

}  // namespace charmix::testing
