// Timing report for the render stage: seconds per 960x540 frame at 16 and 64 spp on a
// ~47k-triangle character (the fox, each triangle split 9x9), with 1 and 2 threads, and
// rays per second. Ratios are against the 1-thread 16-spp frame of the same run, so the
// table reads the same on any machine. Target: <= 1 s at 16 spp on 2 cores.
//   render_bench [MESH.ply|CHARACTER.glb] [--quick]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "io/character_reader.h"
#include "io/ply.h"
#include "render/camera.h"
#include "render/render_mesh.h"
#include "render/renderer.h"

namespace {

using namespace charmix;

// Splits every triangle into n * n by a barycentric grid: the same surface, n^2 triangles.
RenderMesh subdivide(const RenderMesh& in, int n) {
  RenderMesh out;
  out.source = in.source;
  for (size_t f = 0; f < in.triangles.size(); ++f) {
    const auto& t = in.triangles[f];
    auto corner = [&](int k) {
      const auto& p = in.positions[t[k]];
      return Vec3{p[0], p[1], p[2]};
    };
    Vec3 a = corner(0), b = corner(1), c = corner(2);
    int base = int(out.positions.size());
    auto index = [&](int i, int j) { return base + i * (n + 1) - i * (i - 1) / 2 + j; };
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n - i; ++j) {
        Vec3 p = a + (b - a) * (double(j) / n) + (c - a) * (double(i) / n);
        out.positions.push_back({float(p.x), float(p.y), float(p.z)});
        if (!in.labels.empty()) out.labels.push_back(in.labels[t[0]]);
      }
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n - i; ++j) {
        out.triangles.push_back({index(i, j), index(i, j + 1), index(i + 1, j)});
        if (j + 1 < n - i) out.triangles.push_back({index(i, j + 1), index(i + 1, j + 1), index(i + 1, j)});
      }
  }
  computeNormals(out);
  return out;
}

RenderMesh loadMesh(const std::string& path) {
  if (std::filesystem::path(path).extension() == ".ply") return loadRenderMesh(path);
  Character ch = loadCharacter(path);
  RenderMesh m;
  m.source = path;
  for (const Vec3& p : ch.mesh.positions) m.positions.push_back({float(p.x), float(p.y), float(p.z)});
  m.triangles = ch.mesh.triangles;
  m.labels = ch.mesh.labels;
  validateMesh(m);
  computeNormals(m);
  return m;
}

struct Row {
  int spp, threads;
  double seconds, cpuSeconds;  // wall clock; process CPU time (shows a busy machine)
  uint64_t rays, traced;
};

}  // namespace

int main(int argc, char** argv) {
  std::string input =
      (std::filesystem::path(__FILE__).parent_path().parent_path() / "tests/data/characters/fox/Fox.glb")
          .string();
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) quick = true;
    else input = argv[i];
  }
  RenderMesh base = loadMesh(input);
  // Aim for ~50k triangles whatever the input's size.
  int n = std::max(1, int(std::lround(std::sqrt(50000.0 / base.triangles.size()))));
  RenderMesh mesh = n > 1 ? subdivide(base, n) : base;
  validateMesh(mesh);
  RenderOptions o;
  o.width = 960;
  o.height = 540;
  o.material = Material::Parts;
  Camera cam = frameMesh(mesh, o.width, o.height, 30, 35, 12, 1.15);
  std::printf("render_bench: %s, %zu -> %zu triangles (split %dx%d), %dx%d\n", input.c_str(),
              base.triangles.size(), mesh.triangles.size(), n, n, o.width, o.height);

  auto timeFrame = [&](int spp, int threads, int repeats) {
    o.samplesPerPixel = spp;
    o.threads = threads;
    Row r{spp, threads, 1e30, 0, 0, 0};
    for (int k = 0; k < repeats; ++k) {  // best of: the least disturbed by other work
      auto t0 = std::chrono::steady_clock::now();
      std::clock_t c0 = std::clock();
      RenderedImage img = renderImage(mesh, cam, Lighting{}, o);
      double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (s < r.seconds) {
        r.seconds = s;
        r.cpuSeconds = double(std::clock() - c0) / CLOCKS_PER_SEC;
        r.rays = img.rays;
        r.traced = img.tracedRays;
      }
    }
    return r;
  };
  std::vector<Row> rows;
  const int reps = quick ? 1 : 3;
  for (int spp : {16, 64})
    for (int threads : {1, 2}) rows.push_back(timeFrame(spp, threads, spp == 64 ? std::max(1, reps - 1) : reps));
  const Row& baseline = rows[0];
  std::printf("\n| spp | threads | s/frame | x baseline | CPU s | Mrays/s (queries) | Mrays/s (Embree) |\n");
  std::printf("|----:|--------:|--------:|-----------:|------:|------------------:|-----------------:|\n");
  for (const Row& r : rows)
    std::printf("| %3d | %7d | %7.3f | %10.2f | %5.2f | %17.2f | %16.2f |\n", r.spp, r.threads,
                r.seconds, r.seconds / baseline.seconds, r.cpuSeconds, r.rays / r.seconds * 1e-6,
                r.traced / r.seconds * 1e-6);
  std::printf("\nqueries: %.3g rays per 16-spp frame (primary + sun + sky per hit); Embree traced "
              "%.3g (the rest cannot reach the character's box)\n",
              double(rows[0].rays), double(rows[0].traced));
  std::printf("\nbaseline: 16 spp, 1 thread, %.3f s. target <= 1 s at 16 spp on 2 cores: %s\n",
              baseline.seconds, rows[1].seconds <= 1.0 ? "met" : "NOT met");
  return 0;
}
