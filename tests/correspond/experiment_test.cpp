// Not a check: scores the labelled set under settings named in CHARMIX_EXP
// ("name=value;name=value;..." sets, separated by '|'; or the file CHARMIX_EXP_FILE names),
// one line per set, to compare combined choices quickly. CHARMIX_EXP_BONES=1 adds each
// pair's bones, CHARMIX_EXP_VERBOSE=1 the wrong bones, CHARMIX_EXP_PAIR=text the whole
// correspondence of the labelled pairs whose file name holds it, and
// CHARMIX_EXP_CHARACTERS=source,target that of any two bundled characters. Run with
// --gtest_also_run_disabled_tests --gtest_filter=Experiment.*.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>

#include "correspond/labelled_set.h"
#include "correspond/test_skeletons.h"

namespace charmix::testing {

TEST(Experiment, DISABLED_Settings) {
  const char* spec = std::getenv("CHARMIX_EXP");
  const bool verbose = std::getenv("CHARMIX_EXP_VERBOSE") != nullptr;
  auto set = loadLabelledSet();
  std::stringstream all(spec ? spec : "");
  if (const char* file = std::getenv("CHARMIX_EXP_FILE")) {  // for long lists
    std::ifstream in(file);
    all.str(std::string(std::istreambuf_iterator<char>(in), {}));
  }
  std::string one;
  while (std::getline(all, one, '|')) {
    CostSettings c;
    try {
      c = settingsFromSpec(one);
    } catch (const std::exception& e) {
      std::printf("%s\n", e.what());
      continue;
    }
    SetScore s = scoreSet(set, c);
    std::string fails;
    int breaks = 0;  // correspondences that break a hierarchy
    for (const LabelledPair& p : set) {
      const RigFile& a = characterRig(p.source);
      const RigFile& b = characterRig(p.target);
      breaks += !hierarchyBreak(a.skeleton, b.skeleton,
                                correspondSkeletons(a.skeleton, a.height, b.skeleton, b.height, c).pairs)
                     .empty();
    }
    if (std::getenv("CHARMIX_EXP_BONES"))
      for (size_t i = 0; i < set.size(); ++i)
        std::printf("BONES %-58s %d/%d\n", set[i].file.c_str(), s.perPair[i].bonesRight,
                    s.perPair[i].bones);
    for (size_t i = 0; i < set.size(); ++i)
      if (!s.perPair[i].fullyRight()) {
        fails += " " + set[i].file.substr(0, set[i].file.size() - 5);
        if (verbose)
          for (const std::string& w : s.perPair[i].wrong) fails += "\n      " + w;
        if (verbose)
          for (const std::string& w : s.perPair[i].lost) fails += "\n      lost " + w;
      }
    std::vector<std::pair<std::string, std::string>> show;
    if (const char* only = std::getenv("CHARMIX_EXP_PAIR"))
      for (const LabelledPair& p : set)
        if (p.file.find(only) != std::string::npos) show.push_back({p.source, p.target});
    if (const char* chars = std::getenv("CHARMIX_EXP_CHARACTERS")) {  // "source,target"
      std::string both = chars;
      size_t comma = both.find(',');
      if (comma != std::string::npos)
        show.push_back({both.substr(0, comma), both.substr(comma + 1)});
    }
    for (const auto& [sourceName, targetName] : show) {
      const RigFile& a = characterRig(sourceName);
      const RigFile& b = characterRig(targetName);
      SkeletonCorrespondence m = correspondSkeletons(a.skeleton, a.height, b.skeleton, b.height, c);
      std::printf("PAIRS %s -> %s total %.3f\n", sourceName.c_str(), targetName.c_str(),
                  m.totalCost);
      for (const BonePair& bp : m.pairs)
        std::printf("      %-40s -> %-40s %7.3f\n", boneNames(a.skeleton, bp.source).c_str(),
                    boneNames(b.skeleton, bp.target).c_str(), bp.cost);
    }
    // The procedural answers (as procedural_test.cpp checks them): a one-bone neck against
    // a three-bone one, a biped's legs against a quadruped's hind legs (and its arms
    // against the forelegs), a forced swap of the arms carrying the forearms along.
    int proc = 0;
    {
      Skeleton a = biped(1), b = biped(3);
      auto m = correspondSkeletons(a, 0, b, 0, c);
      proc += partnersOf(m, a, b, "neck1") == "neck1,neck2,neck3" &&
              partnersOf(m, a, b, "head") == "head";
    }
    {
      Skeleton a = biped(1), b = quadruped(false);
      auto m = correspondSkeletons(a, 0, b, 0, c);
      proc += partnersOf(m, a, b, "thigh.L") == "backleg.L" &&
              partnersOf(m, a, b, "shin.R") == "backshin.R";
      proc += partnersOf(m, a, b, "upperarm.L") == "frontleg.L";
      if (std::getenv("CHARMIX_EXP_PROC"))
        for (const BonePair& bp : m.pairs)
          std::printf("PROC %s -> %s\n", boneNames(a, bp.source).c_str(), boneNames(b, bp.target).c_str());
    }
    {
      Skeleton a = biped(), b = biped();
      MatchConstraints mc;
      mc.pairs = {{a.find("upperarm.L"), b.find("upperarm.R")}, {a.find("upperarm.R"), b.find("upperarm.L")}};
      auto m = correspondSkeletons(a, 0, b, 0, c, mc);
      proc += partnersOf(m, a, b, "forearm.L") == "forearm.R";
    }
    const size_t lost = s.partsLost();
    std::printf("EXP %2d/%d %5.1f%% HB %d lost %zu proc %d/4 [%s] fails:%s\n", s.pairsRight, s.pairs,
                100 * s.boneAccuracy(), breaks, lost, proc, one.c_str(), fails.c_str());
  }
}

}  // namespace charmix::testing
