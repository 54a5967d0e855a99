/// @file voxel_budget.h
/// @brief A cap on the voxels a stage may allocate, so that a resolution or voxel size
/// that would exhaust memory is refused with a clear error instead of the OS's kill.
#pragma once

#include <string>

namespace charmix {

/// The built-in budget: 2^30 dense-equivalent voxels.
inline constexpr double kDefaultVoxelBudget = 1073741824.0;

/// The budget in effect when no flag gives one: $CHARMIX_VOXEL_BUDGET if set, else
/// kDefaultVoxelBudget. @throws ConfigError when the variable is not a positive number.
double defaultVoxelBudget();

/// The usage default shown for --voxel-budget ("1073741824, or $CHARMIX_VOXEL_BUDGET").
std::string voxelBudgetHelp();

/// Refuses work that needs `voxels` dense-equivalent voxels (a count, may exceed any
/// integer type) when it exceeds `budget`.
/// @throws InputError naming `file` and `field` (the flag or key that sets the size).
void checkVoxelBudget(double voxels, double budget, const std::string& file,
                      const std::string& field);

}  // namespace charmix
