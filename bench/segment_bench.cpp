// Segment-stage timings per shared character. The baseline in the same run is tinygltf's
// own parse of the file (BM_ParseOnly): BM_LoadCharacter / BM_ParseOnly is what rig
// ingestion (skinning, validation, labels, tails, frames) costs on top of reading glTF.
// Run: scripts/build bench && build/bench/bench/segment_bench
#include <benchmark/benchmark.h>
#include <tiny_gltf.h>

#include <cstring>
#include <filesystem>
#include <string>

#include "io/character_reader.h"
#include "segment/segment.h"

namespace {

const char* kFiles[] = {"cesium_man/CesiumMan.glb", "fox/Fox.glb",
                        "quaternius_horse/Horse.gltf", "luanti_spider/gltf_spider_animated.gltf",
                        "robot_expressive/RobotExpressive.glb"};

std::string path(int i) { return std::string(CHARMIX_TEST_DATA) + "/characters/" + kFiles[i]; }

bool noImages(tinygltf::Image*, const int, std::string*, std::string*, int, int,
              const unsigned char*, int, void*) {
  return true;
}

void BM_ParseOnly(benchmark::State& state) {
  std::string p = path(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(noImages, nullptr);
    tinygltf::Model m;
    std::string err, warn;
    bool ok = p.size() > 4 && p.substr(p.size() - 4) == ".glb"
                  ? loader.LoadBinaryFromFile(&m, &err, &warn, p)
                  : loader.LoadASCIIFromFile(&m, &err, &warn, p);
    benchmark::DoNotOptimize(ok);
  }
  state.SetLabel(kFiles[state.range(0)]);
}

void BM_LoadCharacter(benchmark::State& state) {
  std::string p = path(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(charmix::loadCharacter(p));
  state.SetLabel(kFiles[state.range(0)]);
}

void BM_SegmentStage(benchmark::State& state) {
  std::string out = (std::filesystem::temp_directory_path() / "charmix-bench-segment").string();
  charmix::SegmentSettings s;
  s.input = path(static_cast<int>(state.range(0)));
  s.outputDir = out;
  s.force = true;
  for (auto _ : state) benchmark::DoNotOptimize(charmix::runSegment(s));
  std::filesystem::remove_all(out);
  state.SetLabel(kFiles[state.range(0)]);
}

BENCHMARK(BM_ParseOnly)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LoadCharacter)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SegmentStage)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
