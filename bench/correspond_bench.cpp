// Correspondence of two random 60-bone skeletons (target: under 1 s), and of real pairs.
#include <benchmark/benchmark.h>

#include <random>

#include "correspond/skeleton_correspondence.h"

namespace {

using namespace charmix;

/// A random tree of `n` bones: each bone hangs under one of the few bones before it, so
/// chains and forks mix as in character rigs; heads step away from the parent's head.
Skeleton randomSkeleton(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Skeleton sk;
  for (int i = 0; i < n; ++i) {
    Bone b;
    b.name = "b" + std::to_string(i);
    b.parent = i == 0 ? -1 : std::max(0, i - 1 - int(rng() % 4));
    b.level = b.parent < 0 ? 0 : sk.bones[b.parent].level + 1;
    b.head = b.parent < 0 ? Vec3{} : sk.bones[b.parent].tail;
    b.tail = b.head + Vec3{u(rng), u(rng), u(rng)} * 0.3;
    b.length = length(b.tail - b.head);
    b.frame = minimalRotation({0, 1, 0}, normalize(b.tail - b.head), {1, 0, 0});
    b.partVertices = 10;
    if (b.parent >= 0) sk.bones[b.parent].children.push_back(i);
    sk.bones.push_back(b);
  }
  return sk;
}

void BM_Correspond60x60(benchmark::State& state) {
  Skeleton a = randomSkeleton(int(state.range(0)), 1), b = randomSkeleton(int(state.range(0)), 2);
  CostSettings settings;
  for (auto _ : state) {
    SkeletonCorrespondence m = correspondSkeletons(a, 0, b, 0, settings);
    benchmark::DoNotOptimize(m.totalCost);
  }
}
BENCHMARK(BM_Correspond60x60)->Arg(60)->Arg(120)->Unit(benchmark::kMillisecond);

/// The same pairs with forks not flattened (the defaults flatten them, trying each
/// child's fork expansion per pair): the baseline in the same run.
void BM_Correspond60x60NotFlattened(benchmark::State& state) {
  Skeleton a = randomSkeleton(int(state.range(0)), 1), b = randomSkeleton(int(state.range(0)), 2);
  CostSettings settings;
  settings.flattenForks = false;
  for (auto _ : state) {
    SkeletonCorrespondence m = correspondSkeletons(a, 0, b, 0, settings);
    benchmark::DoNotOptimize(m.totalCost);
  }
}
BENCHMARK(BM_Correspond60x60NotFlattened)->Arg(60)->Arg(120)->Unit(benchmark::kMillisecond);

/// `sk` with `k` detached roots (IK controls without geometry) beside random bones' tails.
Skeleton withSatellites(Skeleton sk, int k, unsigned seed) {
  std::mt19937 rng(seed);
  for (int i = 0; i < k; ++i) {
    Bone b;
    b.name = "ik" + std::to_string(i);
    b.head = sk.bones[rng() % sk.bones.size()].tail;
    b.tail = b.head + Vec3{0, 0, 0.1};
    b.length = 0.1;
    b.frame = minimalRotation({0, 1, 0}, {0, 0, 1}, {1, 0, 0});
    sk.bones.push_back(b);
  }
  return sk;
}

/// 60 x 60 bones with 8 satellites each: the satellite rule (argument 1) solves twice;
/// argument 0 is the same pair without it, the baseline in the same run.
void BM_Correspond60x60Satellites(benchmark::State& state) {
  Skeleton a = withSatellites(randomSkeleton(60, 5), 8, 7);
  Skeleton b = withSatellites(randomSkeleton(60, 6), 8, 8);
  CostSettings settings;
  settings.detachedRootsFollowLimbs = state.range(0) != 0;
  for (auto _ : state) {
    SkeletonCorrespondence m = correspondSkeletons(a, 0, b, 0, settings);
    benchmark::DoNotOptimize(m.totalCost);
  }
}
BENCHMARK(BM_Correspond60x60Satellites)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

/// 60 x 60 random bones with the repairs (argument 1: lost limbs, tips, head chains and
/// heads checked after each solve and re-solved with them forced) against the same pair
/// without (0).
void BM_Correspond60x60Repair(benchmark::State& state) {
  Skeleton a = randomSkeleton(60, 3), b = randomSkeleton(60, 4);
  CostSettings settings;
  if (state.range(0) == 0) settings.repairsOff();
  for (auto _ : state) {
    SkeletonCorrespondence m = correspondSkeletons(a, 0, b, 0, settings);
    benchmark::DoNotOptimize(m.totalCost);
  }
}
BENCHMARK(BM_Correspond60x60Repair)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
