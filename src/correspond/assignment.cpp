#include "correspond/assignment.h"

#include <algorithm>
#include <limits>

namespace charmix {

std::vector<int> solveAssignment(const CostMatrix& c) {
  // Shortest augmenting paths with potentials on an n <= m problem (transpose otherwise).
  const bool transposed = c.rows > c.cols;
  const int n = transposed ? c.cols : c.rows;
  const int m = transposed ? c.rows : c.cols;
  auto cost = [&](int i, int j) {
    double v = transposed ? c.at(j, i) : c.at(i, j);
    return std::min(v, kForbidden);  // keeps the arithmetic finite
  };
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0), v(m + 1, 0);
  std::vector<int> p(m + 1, 0), way(m + 1, 0);  // p[j]: row (1-based) matched to column j
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::vector<double> minv(m + 1, inf);
    std::vector<char> used(m + 1, 0);
    do {
      used[j0] = 1;
      int i0 = p[j0], j1 = 0;
      double delta = inf;
      for (int j = 1; j <= m; ++j) {
        if (used[j]) continue;
        double cur = cost(i0 - 1, j - 1) - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      int j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> result(c.rows, -1);
  for (int j = 1; j <= m; ++j) {
    if (p[j] == 0) continue;
    if (transposed)
      result[j - 1] = p[j] - 1;
    else
      result[p[j] - 1] = j - 1;
  }
  return result;
}

VoidAssignment solveWithVoid(const CostMatrix& pair, const std::vector<double>& rowVoid,
                             const std::vector<double>& colVoid, bool requirePair) {
  const int n = pair.rows, m = pair.cols, N = n + m;
  VoidAssignment r;
  r.rowToCol.assign(n, -1);
  CostMatrix big(N, N, kForbidden);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) big.at(i, j) = pair.at(i, j);
    big.at(i, m + i) = rowVoid[i];  // row i to void (only its own void slot)
  }
  for (int j = 0; j < m; ++j) {
    big.at(n + j, j) = colVoid[j];  // void to column j
    for (int k = 0; k < n; ++k) big.at(n + j, m + k) = 0;  // void to void is free
  }
  std::vector<int> a = solveAssignment(big);
  double total = 0;
  for (int i = 0; i < N; ++i) {
    double c = big.at(i, a[i]);
    if (c >= kForbidden) {
      r.cost = kForbidden;
      return r;
    }
    total += c;
    if (i < n && a[i] < m) {
      r.rowToCol[i] = a[i];
      ++r.pairs;
    }
  }
  r.cost = total;
  if (requirePair && r.pairs == 0) {
    // Xu et al.: "no real pair" is not a match of the two sets at all. The best
    // assignment forcing one pair is the cheapest single forced pair plus its re-solve;
    // trying each allowed pair keeps it exact for the small child sets seen here.
    VoidAssignment best;
    best.cost = kForbidden;
    best.rowToCol.assign(n, -1);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < m; ++j) {
        if (pair.at(i, j) >= kForbidden) continue;
        CostMatrix sub(n - 1, m - 1);
        std::vector<double> rv, cv;
        for (int ii = 0, si = 0; ii < n; ++ii) {
          if (ii == i) continue;
          rv.push_back(rowVoid[ii]);
          for (int jj = 0, sj = 0; jj < m; ++jj) {
            if (jj == j) continue;
            sub.at(si, sj++) = pair.at(ii, jj);
          }
          ++si;
        }
        for (int jj = 0; jj < m; ++jj)
          if (jj != j) cv.push_back(colVoid[jj]);
        VoidAssignment s = solveWithVoid(sub, rv, cv, false);
        if (s.cost >= kForbidden) continue;
        double c = s.cost + pair.at(i, j);
        if (c < best.cost) {
          best.cost = c;
          best.rowToCol.assign(n, -1);
          best.rowToCol[i] = j;
          best.pairs = 1;
          for (int ii = 0, si = 0; ii < n; ++ii) {
            if (ii == i) continue;
            int sj = s.rowToCol[si++];
            if (sj < 0) continue;
            best.rowToCol[ii] = sj < j ? sj : sj + 1;
            ++best.pairs;
          }
        }
      }
    return best;
  }
  return r;
}

}  // namespace charmix
