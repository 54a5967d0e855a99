/// @file assignment.h
/// @brief Exact minimum-cost assignment: the rectangular linear sum assignment problem
/// (shortest augmenting paths, Jonker–Volgenant style, O(n² m)) and the "assignment with
/// void" of Xu et al. [XLY*22], where every row and column may instead go to void.
#pragma once

#include <cstddef>
#include <vector>

namespace charmix {

/// Costs not allowed as a match. Any cost >= kForbidden is treated as impossible.
inline constexpr double kForbidden = 1e18;

/// A dense rows × cols cost matrix, row-major.
struct CostMatrix {
  int rows = 0, cols = 0;
  std::vector<double> cost;  ///< rows * cols
  CostMatrix() = default;
  CostMatrix(int r, int c, double fill = 0) : rows(r), cols(c), cost(std::size_t(r) * c, fill) {}
  double& at(int r, int c) { return cost[std::size_t(r) * cols + c]; }
  double at(int r, int c) const { return cost[std::size_t(r) * cols + c]; }
};

/// Minimum-cost matching of min(rows, cols) pairs (scipy's linear_sum_assignment).
/// Returns the column of each row, -1 for rows left unmatched (only when rows > cols).
/// Entries >= kForbidden are avoided whenever a matching without them exists.
std::vector<int> solveAssignment(const CostMatrix& c);

/// Result of an assignment with void.
struct VoidAssignment {
  double cost = 0;             ///< total; kForbidden when infeasible
  std::vector<int> rowToCol;   ///< per row: matched column, or -1 for void
  int pairs = 0;               ///< number of real (row, column) pairs
};

/// Optimal assignment where row i may pair with column j (cost pair(i, j)) or go to void
/// (rowVoid[i]), and column j may go to void (colVoid[j]); solved exactly on the
/// (rows + cols)² matrix [pair | row-to-void ; void-to-column | 0] [XLY*22].
/// `requirePair`: an assignment with no real pair costs kForbidden (Xu et al.'s rule).
VoidAssignment solveWithVoid(const CostMatrix& pair, const std::vector<double>& rowVoid,
                             const std::vector<double>& colVoid, bool requirePair);

}  // namespace charmix
