#include "core/voxel_budget.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/errors.h"

namespace charmix {

double defaultVoxelBudget() {
  const char* env = std::getenv("CHARMIX_VOXEL_BUDGET");
  if (!env || !*env) return kDefaultVoxelBudget;
  char* end = nullptr;
  double v = std::strtod(env, &end);
  if (end == env || *end != '\0' || !(v >= 1) || !std::isfinite(v))
    throw ConfigError(std::string("CHARMIX_VOXEL_BUDGET: '") + env +
                      "' is not a positive voxel count");
  return v;
}

std::string voxelBudgetHelp() {
  return "max dense-equivalent voxels (default 2^30 = 1073741824, or $CHARMIX_VOXEL_BUDGET)";
}

void checkVoxelBudget(double voxels, double budget, const std::string& file,
                      const std::string& field) {
  if (voxels <= budget) return;  // also false for NaN: refused below
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "needs %.3g voxels, over the voxel budget of %.3g (raise --voxel-budget or "
                "CHARMIX_VOXEL_BUDGET, or lower the resolution)",
                voxels, budget);
  throw InputError(file, field, buf);
}

}  // namespace charmix
