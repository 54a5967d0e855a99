// Supplement Table 1 on our labelled set: the leaf-to-leaf terms of Eq. 1 in the paper's
// combinations, with and without the branch-to-branch term (Eq. 2).
#include <gtest/gtest.h>

#include <cstdio>

#include "correspond/labelled_set.h"

namespace charmix::testing {

TEST(Ablation, BranchTermHelpsOnAverageOverTableOneCombinations) {
  auto set = loadLabelledSet();
  struct Row {
    const char* name;
    bool len, pos, hier, oct;
  };
  const Row rows[] = {{"len", 1, 0, 0, 0},           {"pos", 0, 1, 0, 0},
                      {"hier", 0, 0, 1, 0},          {"oct", 0, 0, 0, 1},
                      {"len, pos", 1, 1, 0, 0},      {"hier, oct", 0, 0, 1, 1},
                      {"len, pos, hier", 1, 1, 1, 0}, {"pos, hier, oct", 0, 1, 1, 1},
                      {"len, pos, hier, oct", 1, 1, 1, 1}};
  std::printf("%-22s %22s %22s\n", "terms", "with b-to-b", "without b-to-b");
  std::printf("%-22s %22s %22s\n", "", "pairs (bones)", "pairs (bones)");
  double sumWith = 0, sumWithout = 0;
  for (const Row& r : rows) {
    double acc[2];
    std::string cell[2];
    for (int withBranch = 1; withBranch >= 0; --withBranch) {
      CostSettings c;
      c.length = r.len;
      c.position = r.pos;
      c.level = r.hier;
      c.octant = r.oct;
      c.parentDirection = false;  // Table 1 ablates the paper's four terms only
      c.branchTerm = withBranch;
      SetScore s = scoreSet(set, c);
      acc[withBranch] = s.pairAccuracy();
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.2f (%.1f%%)", s.pairAccuracy(), 100 * s.boneAccuracy());
      cell[withBranch] = buf;
    }
    std::printf("%-22s %22s %22s\n", r.name, cell[1].c_str(), cell[0].c_str());
    sumWith += acc[1];
    sumWithout += acc[0];
  }
  // The paper finds Eq. 2 "essential"; on our set it helps on average over the nine
  // combinations. With it the four-term row ties for the most pairs (0.62, with "pos",
  // "oct" and "len, pos") and has the most bones right (93.7%, parent-direction term off).
  EXPECT_GT(sumWith, sumWithout);
}

}  // namespace charmix::testing
