// The assignment solvers against brute force.
#include "correspond/assignment.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <random>

namespace charmix {
namespace {

double bruteRectangular(const CostMatrix& c) {  // min over injective maps of the smaller side
  bool t = c.rows > c.cols;
  int n = t ? c.cols : c.rows, m = t ? c.rows : c.cols;
  std::vector<int> cols(m);
  for (int j = 0; j < m; ++j) cols[j] = j;
  double best = 1e300;
  std::function<void(int, std::vector<char>&, double)> rec = [&](int i, std::vector<char>& used,
                                                                 double acc) {
    if (i == n) {
      best = std::min(best, acc);
      return;
    }
    for (int j = 0; j < m; ++j)
      if (!used[j]) {
        used[j] = 1;
        rec(i + 1, used, acc + (t ? c.at(j, i) : c.at(i, j)));
        used[j] = 0;
      }
  };
  std::vector<char> used(m, 0);
  rec(0, used, 0);
  return best;
}

double bruteWithVoid(const CostMatrix& c, const std::vector<double>& rv,
                     const std::vector<double>& cv, bool requirePair) {
  double best = kForbidden;
  std::function<void(int, std::vector<char>&, double, int)> rec =
      [&](int i, std::vector<char>& used, double acc, int pairs) {
        if (i == c.rows) {
          for (int j = 0; j < c.cols; ++j)
            if (!used[j]) acc += cv[j];
          if (!requirePair || pairs > 0) best = std::min(best, acc);
          return;
        }
        rec(i + 1, used, acc + rv[i], pairs);
        for (int j = 0; j < c.cols; ++j)
          if (!used[j] && c.at(i, j) < kForbidden) {
            used[j] = 1;
            rec(i + 1, used, acc + c.at(i, j), pairs + 1);
            used[j] = 0;
          }
      };
  std::vector<char> used(c.cols, 0);
  rec(0, used, 0, 0);
  return best;
}

double costOf(const CostMatrix& c, const std::vector<int>& rowToCol) {
  double s = 0;
  for (int i = 0; i < c.rows; ++i)
    if (rowToCol[i] >= 0) s += c.at(i, rowToCol[i]);
  return s;
}

TEST(Assignment, MatchesBruteForceOnRandomSquareAndRectangularMatrices) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2, 5);
  for (int trial = 0; trial < 300; ++trial) {
    int r = 1 + trial % 6, c = 1 + (trial / 6) % 6;
    CostMatrix m(r, c);
    for (double& v : m.cost) v = u(rng);
    std::vector<int> a = solveAssignment(m);
    int matched = 0;
    std::vector<char> usedCol(c, 0);
    for (int i = 0; i < r; ++i)
      if (a[i] >= 0) {
        ++matched;
        ASSERT_FALSE(usedCol[a[i]]) << "column used twice";
        usedCol[a[i]] = 1;
      }
    EXPECT_EQ(matched, std::min(r, c));
    EXPECT_NEAR(costOf(m, a), bruteRectangular(m), 1e-9) << r << "x" << c;
  }
}

TEST(Assignment, WithVoidMatchesBruteForce) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 3);
  for (int trial = 0; trial < 300; ++trial) {
    int r = trial % 5, c = (trial / 5) % 5;
    CostMatrix m(r, c);
    for (double& v : m.cost) v = (rng() % 7 == 0) ? kForbidden : u(rng);
    std::vector<double> rv(r), cv(c);
    for (double& v : rv) v = u(rng);
    for (double& v : cv) v = u(rng);
    for (bool require : {false, true}) {
      VoidAssignment a = solveWithVoid(m, rv, cv, require);
      double expect = bruteWithVoid(m, rv, cv, require);
      if (expect >= kForbidden) {
        EXPECT_GE(a.cost, kForbidden);
        continue;
      }
      ASSERT_NEAR(a.cost, expect, 1e-9) << r << "x" << c << " require " << require;
      // The reported assignment has the reported cost.
      double s = 0;
      std::vector<char> usedCol(c, 0);
      for (int i = 0; i < r; ++i) {
        if (a.rowToCol[i] < 0) {
          s += rv[i];
        } else {
          s += m.at(i, a.rowToCol[i]);
          usedCol[a.rowToCol[i]] = 1;
        }
      }
      for (int j = 0; j < c; ++j)
        if (!usedCol[j]) s += cv[j];
      EXPECT_NEAR(s, a.cost, 1e-9);
    }
  }
}

TEST(Assignment, RequirePairForcesOneRealPairWhenVoidIsCheaper) {
  CostMatrix m(1, 1, 10);
  VoidAssignment free = solveWithVoid(m, {1}, {1}, false);
  EXPECT_EQ(free.pairs, 0);
  EXPECT_DOUBLE_EQ(free.cost, 2);
  VoidAssignment forced = solveWithVoid(m, {1}, {1}, true);
  EXPECT_EQ(forced.pairs, 1);
  EXPECT_DOUBLE_EQ(forced.cost, 10);
}

}  // namespace
}  // namespace charmix
