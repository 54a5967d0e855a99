// The measurements behind each choice between the paper and the authors' code
// (DESIGN.md): every variant differs from the defaults in one setting.
#include <gtest/gtest.h>

#include <cstdio>
#include <functional>

#include "correspond/labelled_set.h"

namespace charmix::testing {
namespace {

struct Variant {
  const char* name;
  std::function<void(CostSettings&)> change;
  /// False for a choice the labels do not decide (see the setting's comment).
  bool labelsDecide = true;
};

}  // namespace

TEST(Decisions, DefaultsScoreAtLeastAsWellAsEachAlternative) {
  auto set = loadLabelledSet();
  std::vector<Variant> variants = {
      {"defaults", [](CostSettings&) {}},
      {"branch sign: +cos (paper)", [](CostSettings& c) { c.branchSign = BranchSign::PlusCosine; }},
      {"branch sign: -cos (authors)",
       [](CostSettings& c) { c.branchSign = BranchSign::MinusCosine; }},
      {"branch sign: 1-cos", [](CostSettings& c) { c.branchSign = BranchSign::CosineDistance; }},
      {"octant dead zone 0", [](CostSettings& c) { c.octantDeadZone = 0; }},
      {"octant dead zone 0.05", [](CostSettings& c) { c.octantDeadZone = 0.05; }},
      {"octant dead zone 0.1", [](CostSettings& c) { c.octantDeadZone = 0.1; }},
      {"octant: 1 if octants differ",
       [](CostSettings& c) { c.octantRule = OctantRule::DifferentOctant; }},
      {"octant: axis mismatches",
       [](CostSettings& c) { c.octantRule = OctantRule::AxisMismatches; }},
      {"octant: ternary axis mismatches",
       [](CostSettings& c) { c.octantRule = OctantRule::TernaryMismatches; }},
      {"octant: soft ternary mismatches",
       [](CostSettings& c) { c.octantRule = OctantRule::SoftMismatches; }},
      {"octant: soft ternary, dead zone 0.2",
       [](CostSettings& c) {
         c.octantRule = OctantRule::SoftMismatches;
         c.octantDeadZone = 0.2;
       }},
      {"octant dead zone per axis off", [](CostSettings& c) { c.deadZonePerAxis = false; }},
      {"octant lateral dead zone off", [](CostSettings& c) { c.lateralDeadZone = -1; }},
      {"octant lateral dead zone 0.02", [](CostSettings& c) { c.lateralDeadZone = 0.02; }},
      {"octant lateral dead zone 0.05", [](CostSettings& c) { c.lateralDeadZone = 0.05; }},
      {"octant axes: world",
       [](CostSettings& c) { c.octantFrame = CostSettings::OctantFrame::World; }},
      {"octant axes: root bone",
       [](CostSettings& c) { c.octantFrame = CostSettings::OctantFrame::RootBone; }},
      {"octant axes: spine frame",
       [](CostSettings& c) { c.octantFrame = CostSettings::OctantFrame::Spine; }},
      {"spine frame: up to the highest head",
       [](CostSettings& c) { c.normalise.bodyAxisFromStance = false; }},
      {"void: alpha*L (paper)", [](CostSettings& c) { c.voidRule = VoidRule::Paper; }},
      {"void: round(alpha)*L", [](CostSettings& c) { c.voidRule = VoidRule::Rounded; }},
      {"void: (1+round alpha)*L, 5 if >=30 (authors)",
       [](CostSettings& c) { c.voidRule = VoidRule::Authors; }},
      {"parent-direction term on", [](CostSettings& c) { c.parentDirection = true; }},
      {"parent-direction term off", [](CostSettings& c) { c.parentDirection = false; }},
      {"leaf-to-branch pair on", [](CostSettings& c) { c.leafBranchPair = true; }},
      {"leaf-to-branch pair off", [](CostSettings& c) { c.leafBranchPair = false; }},
      {"charge skipped branches on", [](CostSettings& c) { c.chargeSkippedBranches = true; }},
      {"charge skipped branches off", [](CostSettings& c) { c.chargeSkippedBranches = false; }},
      {"absorb interior void runs on", [](CostSettings& c) { c.absorbInteriorRuns = true; }},
      {"absorb interior void runs off", [](CostSettings& c) { c.absorbInteriorRuns = false; }},
      {"absorb root void runs off", [](CostSettings& c) { c.absorbRootRuns = false; }},
      {"pair with all children void on", [](CostSettings& c) { c.pairWithAllChildrenVoid = true; }},
      {"pair with all children void off",
       [](CostSettings& c) { c.pairWithAllChildrenVoid = false; }},
      {"flatten forks on", [](CostSettings& c) { c.flattenForks = true; }},
      {"flatten forks off", [](CostSettings& c) { c.flattenForks = false; }},
      {"centre: root head as stored", [](CostSettings& c) { c.normalise.skipHelperRoots = false; }},
      {"levels: count forks only", [](CostSettings& c) { c.normalise.levelCountsForks = true; }},
      {"levels: count every bone", [](CostSettings& c) { c.normalise.levelCountsForks = false; }},
      {"levels: from the stored root",
       [](CostSettings& c) { c.normalise.levelsFromBodyRoot = false; }},
      {"levels: charged per skipped bone",
       [](CostSettings& c) { c.levelRule = CostSettings::LevelRule::Skips; }},
      {"levels: per skip, flatten forks",
       [](CostSettings& c) {
         c.levelRule = CostSettings::LevelRule::Skips;
         c.flattenForks = true;
       }},
      {"branch pairs pay Eq. 1 too", [](CostSettings& c) { c.branchPairsPayEqOne = true; }},
      {"scale: largest extent", [](CostSettings& c) { c.normalise.scaleByLargestExtent = true; }},
      {"satellites follow their limbs off",
       [](CostSettings& c) { c.detachedRootsFollowLimbs = false; }},
      {"satellites pair regardless of geometry",
       [](CostSettings& c) { c.satellitesPairByGeometry = false; }},
      {"limb tops from the body root", [](CostSettings& c) { c.limbTopsFromLimbCentre = false; }},
      {"body spokes join the pair below", [](CostSettings& c) { c.bodySpokesStayVoid = false; }},
      {"bulky spine runs stay void", [](CostSettings& c) { c.spineRunsJoinBelow = false; }},
      {"repairs moving another limb refused",
       [](CostSettings& c) { c.repairsPinOtherLimbs = false; }},
      {"flatten forks, skipped bones free",
       [](CostSettings& c) {
         c.flattenForks = true;
         c.flattenSkipFactor = 0;
       }},
      {"flatten forks free, levels per skip",
       [](CostSettings& c) {
         c.flattenForks = true;
         c.flattenSkipFactor = 0;
         c.levelRule = CostSettings::LevelRule::Skips;
       }},
      {"arc term on leaves 0.5", [](CostSettings& c) { c.arcWeight = 0.5; }},
      {"void by part volume, weight 8", [](CostSettings& c) { c.voidGeometryWeight = 8; }},
      {"void by part volume, weight 12", [](CostSettings& c) { c.voidGeometryWeight = 12; }},
      {"flattened forks' bones at full charge", [](CostSettings& c) { c.flattenSkipFactor = 1; }},
      {"absorb runs down to a fork off", [](CostSettings& c) { c.absorbForkRuns = false; }},
      {"left-right mismatch counts 1", [](CostSettings& c) { c.lateralWeight = 1; }},
      {"direction term on limb roots too",
       [](CostSettings& c) { c.directionSkipsLimbRoots = false; }},
      {"direction term on branch pairs at weight 0.75",
       [](CostSettings& c) { c.branchDirectionWeight = 0.75; }},
      {"skipped bones pay the whole volume term",
       [](CostSettings& c) { c.skipGeometryFactor = 1; }},
      {"void by part volume off", [](CostSettings& c) { c.voidGeometryWeight = 0; }},
      {"skipped bones free of the volume term",
       [](CostSettings& c) { c.skipPaysGeometry = false; }},
      {"Algorithm 1 chains may stay void", [](CostSettings& c) { c.chainsMayStayVoid = true; }},
      {"spoke direction term off", [](CostSettings& c) { c.midlineSpokeDirectionWeight = 0; }},
      {"spoke direction term at weight 1",
       [](CostSettings& c) { c.midlineSpokeDirectionWeight = 1; }},
      {"opposed spokes may pair", [](CostSettings& c) { c.opposedSpokesStayApart = false; }},
      {"repairs off", [](CostSettings& c) { c.repairsOff(); }},
      {"lost limbs repaired only",
       [](CostSettings& c) { c.repairLostTips = c.repairHeadChains = c.repairLostHeads = false; }},
      {"lost tips repaired only",
       [](CostSettings& c) { c.repairLostLimbs = c.repairHeadChains = c.repairLostHeads = false; }},
      {"head chains left off their heads", [](CostSettings& c) { c.repairHeadChains = false; }},
      {"lost heads not repaired", [](CostSettings& c) { c.repairLostHeads = false; }},
      {"bulky spokes keep their pairs", [](CostSettings& c) { c.bulkySpokesLeavePairs = false; }},
      {"limb tops may take satellites", [](CostSettings& c) { c.limbTopsNotSatellites = false; }},
      {"repairs move displaced partners",
       [](CostSettings& c) { c.repairVoidsDisplacedPartners = false; }},
  };
  std::printf("%-48s %8s %10s\n", "variant", "pairs", "bones");
  SetScore defaults;
  for (const Variant& v : variants) {
    CostSettings c;
    v.change(c);
    SetScore s = scoreSet(set, c);
    if (std::string(v.name) == "defaults") defaults = s;
    std::printf("%-48s %3d/%-4d %5.1f%%\n", v.name, s.pairsRight, s.pairs, 100 * s.boneAccuracy());
    if (v.labelsDecide) {
      EXPECT_GE(defaults.pairsRight, s.pairsRight) << v.name;
    }
  }
}

}  // namespace charmix::testing

namespace charmix::testing {

// Not a check: the search over combined choices used to pick the defaults. Run with
// --gtest_also_run_disabled_tests --gtest_filter=Decisions.DISABLED_GridSearch.
TEST(Decisions, DISABLED_GridSearch) {
  auto set = loadLabelledSet();
  for (double lw : {0.25, 0.5, 1.0})
    for (double ow : {0.5, 1.0, 2.0})
      for (double pw : {0.5, 1.0, 2.0, 4.0})
        for (bool perAxis : {false, true})
          for (double dz : {0.05, 0.1}) {
            CostSettings c;
            c.levelWeight = lw;
            c.octantWeight = ow;
            c.positionWeight = pw;
            c.deadZonePerAxis = perAxis;
            c.octantDeadZone = dz;
            SetScore s = scoreSet(set, c);
            std::printf("GRID %2d %5.1f lw%.2f ow%.1f pw%.1f axis%d dz%.2f\n", s.pairsRight,
                        100 * s.boneAccuracy(), lw, ow, pw, perAxis, dz);
          }
}

}  // namespace charmix::testing
