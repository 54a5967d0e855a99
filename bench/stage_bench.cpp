// Per-stage timings on two shared pairs, fox -> cesium_man and quaternius_horse ->
// kaykit_mannequin_medium: segment, voxelize (and its baseline, plain OpenVDB
// meshToLevelSet of the same patches), correspond, unify, pose (the source's walk at its
// middle frame), blend in every mode and render, at 128 and 256 voxels and with 1 and 2
// TBB threads (tbb::global_control). Each benchmark runs the stage's library entry point,
// files in and files out, as the executable does. A blend mode the library refuses
// (UnsupportedError) is reported as an error "not available: ...", so new modes appear
// without editing this file. Inputs for later stages are made once, lazily, in a
// temporary folder.
// Run: scripts/build bench && build/bench/bench/stage_bench --benchmark_repetitions=3
//   (scripts/bench-report runs it with JSON output and writes renders/bench/report.md)
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <tuple>

#include <unistd.h>

#include "blend/blend.h"
#include "core/errors.h"
#include "correspond/correspond.h"
#include "io/rig_json.h"
#include "openvdb_baseline.h"
#include "pose/pose_stage.h"
#include "render/render_stage.h"
#include "segment/segment.h"
#include "unify/unify.h"
#include "voxelize/voxelize.h"

namespace fs = std::filesystem;
using namespace charmix;

namespace {

struct CharacterFile {
  const char* name;
  const char* file;  ///< under tests/data/characters/<name>/
};
const CharacterFile kCharacters[] = {{"fox", "Fox.glb"},
                                     {"cesium_man", "CesiumMan.glb"},
                                     {"quaternius_horse", "Horse.gltf"},
                                     {"kaykit_mannequin_medium", "Rig_Medium_MovementBasic.glb"}};
struct PairSpec {
  int source, target;  ///< indices into kCharacters
};
const PairSpec kPairs[] = {{0, 1}, {2, 3}};
const char* kModes[] = {"rigid", "revoxelize", "advect"};
constexpr double kT = 0.5;

std::string pairName(int p) {
  return std::string(kCharacters[kPairs[p].source].name) + "->" +
         kCharacters[kPairs[p].target].name;
}

/// The stage inputs, each made on first use and kept for the process.
class Workspace {
 public:
  Workspace()
      : root_(fs::temp_directory_path() / ("charmix-stage-bench-" + std::to_string(::getpid()))) {
    fs::create_directories(root_);
  }
  ~Workspace() {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }
  const fs::path& root() const { return root_; }

  std::string input(int c) const {
    return std::string(CHARMIX_TEST_DATA) + "/characters/" + kCharacters[c].name + "/" +
           kCharacters[c].file;
  }
  fs::path characterDir(int c) const { return root_ / kCharacters[c].name; }
  fs::path pairDir(int p) const { return root_ / ("pair" + std::to_string(p)); }

  std::string rig(int c) {
    return once("rig", c, 0, [&] {
      SegmentSettings s;
      s.input = input(c);
      s.outputDir = characterDir(c).string();
      s.force = true;
      return runSegment(s).rigPath;
    });
  }
  std::string parts(int c, int res) {
    return once("parts", c, res, [&] {
      VoxelizeSettings s;
      s.rigPath = rig(c);
      s.outputPath = (characterDir(c) / ("parts" + std::to_string(res) + ".vdb")).string();
      s.resolution = res;
      s.force = true;
      runVoxelize(s);
      return s.outputPath;
    });
  }
  std::string correspondence(int p) {
    return once("corr", p, 0, [&] {
      CorrespondSettings s;
      s.sourceRig = rig(kPairs[p].source);
      s.targetRig = rig(kPairs[p].target);
      fs::create_directories(pairDir(p));
      s.output = (pairDir(p) / "correspondence.json").string();
      s.force = true;
      runCorrespond(s);
      return s.output;
    });
  }
  std::string unified(int p) {
    return once("unified", p, 0, [&] {
      UnifySettings s = unifySettings(p);
      s.outputPath = (pairDir(p) / "unified.json").string();
      runUnify(s);
      return s.outputPath;
    });
  }
  std::string pose(int p) {
    return once("pose", p, 0, [&] {
      PoseSettings s = poseSettings(p);
      s.outputPath = (pairDir(p) / "pose.json").string();
      runPose(s);
      return s.outputPath;
    });
  }
  /// The rigid blend's mesh at `res`: the render benchmark's input.
  std::string blendMesh(int p, int res) {
    return once("mesh", p, res, [&] {
      BlendSettings s = blendSettings(p, "rigid", res);
      s.outputPath = (pairDir(p) / ("blend" + std::to_string(res) + ".vdb")).string();
      s.meshPath = (pairDir(p) / ("blend" + std::to_string(res) + ".ply")).string();
      runBlend(s);
      return s.meshPath;
    });
  }

  UnifySettings unifySettings(int p) {
    UnifySettings s;
    s.correspondencePath = correspondence(p);
    s.sourceRig = rig(kPairs[p].source);
    s.targetRig = rig(kPairs[p].target);
    s.t = kT;
    s.force = true;
    return s;
  }
  /// The source's first clip named like a walk (else its first clip) at its middle frame.
  PoseSettings poseSettings(int p) {
    PoseSettings s;
    s.unifiedPath = unified(p);
    RigFile src = readRigJson(rig(kPairs[p].source));
    if (!src.clips.empty()) {
      const ClipInfo* pick = &src.clips.front();
      for (const ClipInfo& c : src.clips) {
        std::string n = c.name;
        std::transform(n.begin(), n.end(), n.begin(),
                       [](unsigned char ch) { return std::tolower(ch); });
        if (n.find("walk") != std::string::npos) {
          pick = &c;
          break;
        }
      }
      s.clip = "source:#" + std::to_string(pick->index);
      s.frame = static_cast<int>(std::lround(pick->duration * s.fps / 2));
    }
    s.force = true;
    return s;
  }
  BlendSettings blendSettings(int p, const std::string& mode, int res) {
    BlendSettings s;
    s.posePath = pose(p);
    s.t = kT;
    s.sourceParts = parts(kPairs[p].source, res);
    s.targetParts = parts(kPairs[p].target, res);
    s.mode = mode;
    s.force = true;
    return s;
  }

 private:
  template <class F>
  std::string once(const char* what, int i, int res, F make) {
    auto key = std::make_tuple(std::string(what), i, res);
    auto it = made_.find(key);
    if (it != made_.end()) return it->second;
    std::string path = make();
    made_[key] = path;
    return path;
  }

  fs::path root_;
  std::map<std::tuple<std::string, int, int>, std::string> made_;
};

Workspace& workspace() {
  static Workspace w;
  return w;
}

/// Runs `setup` (untimed, all cores: it may make inputs), then `body` once per iteration
/// under a `threads` limit. A failure skips the benchmark with its message, prefixed
/// "not available: " when the stage refuses the request as unsupported.
template <class Setup, class Body>
void timed(benchmark::State& state, int threads, Setup setup, Body body) {
  auto skip = [&](const char* prefix, const std::exception& e) {
    state.SkipWithError((std::string(prefix) + e.what()).c_str());
  };
  try {
    setup();
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    for (auto _ : state) body();
  } catch (const UnsupportedError& e) {
    skip("not available: ", e);
  } catch (const std::exception& e) {
    skip("failed: ", e);
  }
}

// Arguments are named in the benchmark names (BM_Blend/pair:0/mode:0/res:128/threads:1);
// scripts/bench-report parses them.

void BM_Segment(benchmark::State& state) {
  const int c = int(state.range(0));
  Workspace& w = workspace();
  SegmentSettings s;
  s.input = w.input(c);
  s.outputDir = (w.root() / "segment-bench" / kCharacters[c].name).string();
  s.force = true;
  timed(
      state, int(state.range(1)), [] {}, [&] { benchmark::DoNotOptimize(runSegment(s)); });
  state.SetLabel(kCharacters[c].name);
}

void BM_Voxelize(benchmark::State& state) {
  const int c = int(state.range(0)), res = int(state.range(1));
  Workspace& w = workspace();
  VoxelizeSettings s;
  timed(
      state, int(state.range(2)),
      [&] {
        s.rigPath = w.rig(c);
        s.outputPath = (w.characterDir(c) / "bench-parts.vdb").string();
        s.resolution = res;
        s.force = true;
      },
      [&] {
        VoxelizeResult r = runVoxelize(s);
        state.counters["grids"] = r.grids;
        state.counters["grid_MiB"] = r.memoryBytes / 1048576.0;
      });
  state.SetLabel(kCharacters[c].name);
}

/// Baseline in the same run: the same patches through plain OpenVDB meshToLevelSet, timed
/// like the stage (inputs read inside the loop; the OpenVDB grids are not written).
void BM_VoxelizeOpenVDB(benchmark::State& state) {
  const int c = int(state.range(0)), res = int(state.range(1));
  Workspace& w = workspace();
  std::string rig;
  timed(
      state, int(state.range(2)), [&] { rig = w.rig(c); },
      [&] {
        OpenVdbBaseline b = openvdbPartsBaseline(rig, res);
        state.counters["grids"] = b.grids;
      });
  state.SetLabel(kCharacters[c].name);
}

void BM_Correspond(benchmark::State& state) {
  const int p = int(state.range(0));
  Workspace& w = workspace();
  CorrespondSettings s;
  timed(
      state, int(state.range(1)),
      [&] {
        s.sourceRig = w.rig(kPairs[p].source);
        s.targetRig = w.rig(kPairs[p].target);
        fs::create_directories(w.pairDir(p));
        s.output = (w.pairDir(p) / "bench-correspondence.json").string();
        s.force = true;
      },
      [&] { benchmark::DoNotOptimize(runCorrespond(s)); });
  state.SetLabel(pairName(p));
}

void BM_Unify(benchmark::State& state) {
  const int p = int(state.range(0));
  Workspace& w = workspace();
  UnifySettings s;
  timed(
      state, int(state.range(1)),
      [&] {
        s = w.unifySettings(p);
        s.outputPath = (w.pairDir(p) / "bench-unified.json").string();
      },
      [&] { benchmark::DoNotOptimize(runUnify(s)); });
  state.SetLabel(pairName(p));
}

void BM_Pose(benchmark::State& state) {
  const int p = int(state.range(0));
  Workspace& w = workspace();
  PoseSettings s;
  timed(
      state, int(state.range(1)),
      [&] {
        s = w.poseSettings(p);
        s.outputPath = (w.pairDir(p) / "bench-pose.json").string();
      },
      [&] { benchmark::DoNotOptimize(runPose(s)); });
  state.SetLabel(pairName(p) + " " + s.clip + " frame " + std::to_string(s.frame));
}

void BM_Blend(benchmark::State& state) {
  const int p = int(state.range(0)), res = int(state.range(2));
  const std::string mode = kModes[state.range(1)];
  Workspace& w = workspace();
  BlendSettings s;
  timed(
      state, int(state.range(3)),
      [&] {
        s = w.blendSettings(p, mode, res);
        s.outputPath = (w.pairDir(p) / "bench-blend.vdb").string();
        s.meshPath = (w.pairDir(p) / "bench-blend.ply").string();
      },
      [&] {
        BlendResult r = runBlend(s);
        state.counters["band_voxels"] = double(r.bandVoxels);
        state.counters["triangles"] = double(r.meshTriangles);
      });
  state.SetLabel(pairName(p) + " " + mode);
}

/// The default (revoxelize) blend with its mesh coloured by part instead of base colour:
/// BM_Blend's revoxelize run less this one is what the base colours cost a frame.
void BM_BlendPartColours(benchmark::State& state) {
  const int p = int(state.range(0)), res = int(state.range(1));
  Workspace& w = workspace();
  BlendSettings s;
  timed(
      state, int(state.range(2)),
      [&] {
        s = w.blendSettings(p, "revoxelize", res);
        s.outputPath = (w.pairDir(p) / "bench-blend.vdb").string();
        s.meshPath = (w.pairDir(p) / "bench-blend.ply").string();
        s.colours = false;
      },
      [&] { benchmark::DoNotOptimize(runBlend(s)); });
  state.SetLabel(pairName(p) + " revoxelize, part colours");
}

/// The rigid blend's mesh at 480x270, 16 spp, parts material (the demo's frames).
void BM_Render(benchmark::State& state) {
  const int p = int(state.range(0)), res = int(state.range(1)), threads = int(state.range(2));
  Workspace& w = workspace();
  RenderSettings s;
  timed(
      state, threads,
      [&] {
        s.input = w.blendMesh(p, res);
        s.output = (w.pairDir(p) / "bench-frame.exr").string();
        s.options.width = 480;
        s.options.height = 270;
        s.options.samplesPerPixel = 16;
        s.options.material = Material::Parts;
        s.options.threads = threads;
      },
      [&] {
        RenderResult r = runRender(s);
        state.counters["triangles"] = r.triangles;
      });
  state.SetLabel(pairName(p));
}

/// The same frame with material `clay` (mat 0) or `albedo` (mat 1, the mesh's base colours).
void BM_RenderMaterial(benchmark::State& state) {
  const int p = int(state.range(0)), res = int(state.range(1)), threads = int(state.range(3));
  const bool albedo = state.range(2) == 1;
  Workspace& w = workspace();
  RenderSettings s;
  timed(
      state, threads,
      [&] {
        s.input = w.blendMesh(p, res);
        s.output = (w.pairDir(p) / "bench-frame.exr").string();
        s.options.width = 480;
        s.options.height = 270;
        s.options.samplesPerPixel = 16;
        s.options.material = albedo ? Material::Albedo : Material::Clay;
        s.options.threads = threads;
      },
      [&] { benchmark::DoNotOptimize(runRender(s)); });
  state.SetLabel(pairName(p) + (albedo ? " albedo" : " clay"));
}

constexpr int kCharacterCount = int(sizeof kCharacters / sizeof kCharacters[0]);
constexpr int kPairCount = int(sizeof kPairs / sizeof kPairs[0]);
constexpr int kModeCount = int(sizeof kModes / sizeof kModes[0]);

void characterArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"char", "threads"});
  for (int c = 0; c < kCharacterCount; ++c)
    for (int th : {1, 2}) b->Args({c, th});
}
void voxelArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"char", "res", "threads"});
  for (int c = 0; c < kCharacterCount; ++c)
    for (int res : {128, 256})
      for (int th : {1, 2}) b->Args({c, res, th});
}
void pairArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"pair", "threads"});
  for (int p = 0; p < kPairCount; ++p)
    for (int th : {1, 2}) b->Args({p, th});
}
void blendArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"pair", "mode", "res", "threads"});
  for (int p = 0; p < kPairCount; ++p)
    for (int m = 0; m < kModeCount; ++m)
      for (int res : {128, 256})
        for (int th : {1, 2}) b->Args({p, m, res, th});
}
void partColourArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"pair", "res", "threads"});
  for (int p = 0; p < kPairCount; ++p)
    for (int res : {128, 256})
      for (int th : {1, 2}) b->Args({p, res, th});
}
void materialArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"pair", "res", "mat", "threads"});
  for (int p = 0; p < kPairCount; ++p)
    for (int res : {128, 256})
      for (int m : {0, 1})
        for (int th : {1, 2}) b->Args({p, res, m, th});
}
void renderArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"pair", "res", "threads"});
  for (int p = 0; p < kPairCount; ++p)
    for (int res : {128, 256})
      for (int th : {1, 2}) b->Args({p, res, th});
}

// Seconds-long stages run one iteration per repetition; use --benchmark_repetitions for
// a median. Wall time throughout: the stages are multi-threaded.
BENCHMARK(BM_Segment)
    ->Apply(characterArgs)
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Voxelize)
    ->Apply(voxelArgs)
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_VoxelizeOpenVDB)
    ->Apply(voxelArgs)
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Correspond)->Apply(pairArgs)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Unify)->Apply(pairArgs)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Pose)->Apply(pairArgs)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Blend)->Apply(blendArgs)->Iterations(1)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BlendPartColours)
    ->Apply(partColourArgs)
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Render)
    ->Apply(renderArgs)
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderMaterial)
    ->Apply(materialArgs)
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
