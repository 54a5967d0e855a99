// Not a check: prints, for every labelled pair, the wrong bones, both normalised
// skeletons (when a bone is wrong) and each 1-to-1 pair with the terms of its cost, to
// see which term decided a wrong match. Run with --gtest_also_run_disabled_tests
// --gtest_filter=Explain.*; CHARMIX_EXPLAIN_PAIR=text keeps the label files whose name
// holds it, CHARMIX_EXPLAIN_FORCE="srcBone=dstBone,..." forces pairs (as user edits do)
// to compare the total cost of the labelled answer with the chosen one.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>

#include "correspond/hierarchy_match.h"
#include "correspond/labelled_set.h"

namespace charmix::testing {
namespace {

void printTree(const char* title, const Skeleton& sk, const CorrSkeleton& c) {
  std::printf("  %s (%d bones)\n", title, sk.size());
  std::function<void(int, int)> rec = [&](int i, int depth) {
    const CorrSkeleton::Node& n = c.nodes[i];
    std::printf("    %*s%-22s lv%3d head(%6.3f %6.3f %6.3f) len %.3f verts %d vol %.3f\n",
                2 * depth, "", sk.bones[i].name.c_str(), n.level, n.head.x, n.head.y, n.head.z,
                n.length, sk.bones[i].partVertices, n.volumeShare);
    for (int ch : n.children) rec(ch, depth + 1);
  };
  for (int r : c.nodes[c.virtualRoot()].children) rec(r, 0);
}

/// The terms of supplement Eq. 1 for (s, d), each alone.
std::string terms(const CorrSkeleton& S, const CorrSkeleton& D, int s, int d,
                  const CostSettings& settings) {
  auto only = [&](auto set) {
    CostSettings c = settings;
    c.length = c.position = c.level = c.octant = c.parentDirection = false;
    c.midlineSpokeDirectionWeight = 0;
    set(c);
    return BoneCosts(S, D, c).leafToLeaf(s, d);
  };
  char buf[200];
  std::snprintf(
      buf, sizeof buf, "eq1 %.2f: len %.2f pos %.2f lev %.0f oct %.2f dir %.2f spoke %.2f br %.2f",
      BoneCosts(S, D, settings).leafToLeaf(s, d), only([](CostSettings& c) { c.length = true; }),
      only([](CostSettings& c) { c.position = true; }),
      only([](CostSettings& c) { c.level = true; }), only([](CostSettings& c) { c.octant = true; }),
      only([](CostSettings& c) { c.parentDirection = true; }), only([&](CostSettings& c) {
        c.midlineSpokeDirectionWeight = settings.midlineSpokeDirectionWeight;
      }),
      BoneCosts(S, D, settings).branchTerm(s, d));
  return buf;
}

}  // namespace

TEST(Explain, DISABLED_LabelledPairs) {
  const CostSettings settings = settingsFromSpec(std::getenv("CHARMIX_EXP") ? std::getenv("CHARMIX_EXP") : "");
  const char* only = std::getenv("CHARMIX_EXPLAIN_PAIR");
  for (const LabelledPair& p : loadLabelledSet()) {
    if (only && p.file.find(only) == std::string::npos) continue;
    const RigFile& s = characterRig(p.source);
    const RigFile& d = characterRig(p.target);
    MatchConstraints forced;
    if (const char* f = std::getenv("CHARMIX_EXPLAIN_FORCE")) {
      std::string spec = f;
      for (size_t at = 0; at < spec.size();) {
        size_t comma = spec.find(',', at);
        std::string item =
            spec.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
        size_t eq = item.find('=');
        int a = s.skeleton.find(item.substr(0, eq));
        int b = eq == std::string::npos ? -1 : d.skeleton.find(item.substr(eq + 1));
        if (a >= 0 && b >= 0)
          forced.pairs.push_back({a, b});
        else
          std::printf("   (no such pair of bones: %s)\n", item.c_str());
        at = comma == std::string::npos ? spec.size() : comma + 1;
      }
    }
    SkeletonCorrespondence m =
        correspondSkeletons(s.skeleton, s.height, d.skeleton, d.height, settings, forced);
    PairScore score = scorePair(p, m);
    std::printf("== %s: %d/%d bones, void factor %.2f, total %.3f\n", p.file.c_str(),
                score.bonesRight, score.bones, m.voidFactor, m.totalCost);
    for (const std::string& w : score.wrong) std::printf("   WRONG %s\n", w.c_str());
    CorrSkeleton S = normaliseSkeleton(s.skeleton, s.height, settings.normalise);
    CorrSkeleton D = normaliseSkeleton(d.skeleton, d.height, settings.normalise);
    if (!score.fullyRight()) {
      printTree(p.source.c_str(), s.skeleton, S);
      printTree(p.target.c_str(), d.skeleton, D);
    }
    for (const BonePair& bp : m.pairs) {
      const std::string a = boneNames(s.skeleton, bp.source), b = boneNames(d.skeleton, bp.target);
      std::string t = bp.source.size() == 1 && bp.target.size() == 1
                          ? terms(S, D, bp.source[0], bp.target[0], settings)
                          : "";
      std::printf("   %-34s -> %-34s %7.3f  %s\n", a.c_str(), b.c_str(), bp.cost, t.c_str());
    }
  }
}

}  // namespace charmix::testing
