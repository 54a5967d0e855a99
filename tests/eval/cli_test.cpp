// charmix-eval as a user runs it: good input gives the table and a charmix.eval/1 report;
// bad input exits 2 naming the file and the field, and writes nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "io/exr_file.h"
#include "io/ply.h"
#include "io/vdb_surface.h"
#include "testkit/procedural_mesh.h"
#include "testkit/temp_dir.h"

namespace charmix {
namespace {

const std::string kEval = std::string(CHARMIX_BIN_DIR) + "/charmix-eval";

void writeSphere(const std::string& path, Vec3 c, double r) {
  PlyMesh m;
  testing::icosphere(c, r, 5, &m.positions, &m.triangles);
  writePly(path, m, "sphere");
}

/// A level-set sphere of radius r about the origin, voxel size h, as the blend stage writes.
void writeSphereLevelSet(const std::string& path, double r, double h) {
  SurfaceBand band;
  band.voxelSize = h;
  const int n = static_cast<int>(std::ceil(r / h)) + 5;
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j)
      for (int k = -n; k <= n; ++k) {
        double d = length(Vec3{double(i), double(j), double(k)} * h) - r;
        if (std::abs(d) > 3 * h) continue;
        band.ijk.push_back({i, j, k});
        band.values.push_back(static_cast<float>(d));
      }
  writeSurface(path, band, {}, nullptr);
}

nlohmann::json readJson(const std::string& path) {
  return nlohmann::json::parse(testing::readText(path));
}

TEST(EvalCli, MeshAgainstTranslatedMeshWritesTheReportAndTable) {
  testing::TempDir dir;
  writeSphere(dir.file("a.ply"), {0, 0, 0}, 1.0);
  writeSphere(dir.file("b.ply"), {0.25, 0, 0}, 1.0);
  std::string out, err;
  ASSERT_EQ(testing::runCommand(kEval + " --a " + dir.file("a.ply") + " --b " + dir.file("b.ply") +
                                    " --voxel-size 0.05 --samples 20000 -o " + dir.file("r.json"),
                                &out, &err),
            0)
      << err;
  EXPECT_NE(out.find("hausdorff"), std::string::npos) << out;
  nlohmann::json j = readJson(dir.file("r.json"));
  EXPECT_EQ(j["format"], "charmix.eval/1");
  EXPECT_EQ(j["voxel_size_from"], "--voxel-size");
  // Hausdorff distance of a translated copy: the shift (0.25 = 5 voxels).
  EXPECT_NEAR(j["chamfer"]["max"].get<double>(), 0.25, 2e-3);
  EXPECT_NEAR(j["chamfer"]["max_voxels"].get<double>(), 5.0, 0.05);
  EXPECT_NEAR(j["chamfer"]["a_to_b"]["mean"].get<double>(),
              j["chamfer"]["b_to_a"]["mean"].get<double>(), 5e-3);
  EXPECT_EQ(j["a"]["components"], 1);
  EXPECT_NEAR(j["a"]["volume"].get<double>(), 4.18879, 0.01);
  EXPECT_EQ(j["chamfer"]["a_to_b"]["samples"], 20000);
  // The same command again replaces its own report.
  EXPECT_EQ(
      testing::runCommand(kEval + " --a " + dir.file("a.ply") + " --quiet -o " + dir.file("r.json"),
                          &out, &err),
      0)
      << err;
  EXPECT_TRUE(out.empty());
  EXPECT_FALSE(readJson(dir.file("r.json")).contains("chamfer"));
}

// Shapes compared at a common size: a sphere against one twice its size scaled by a half
// is the same sphere; a level set's voxel size scales with its positions.
TEST(EvalCli, ScalesBringTwoSizesOfOneShapeTogether) {
  testing::TempDir dir;
  writeSphere(dir.file("small.ply"), {0, 0, 0}, 1.0);
  writeSphere(dir.file("big.ply"), {0, 0, 0}, 2.0);
  writeSphereLevelSet(dir.file("big.vdb"), 2.0, 0.1);
  std::string out, err;
  ASSERT_EQ(testing::runCommand(kEval + " --a " + dir.file("small.ply") + " --b " + dir.file("big.ply") +
                                    " --scale-b 0.5 --voxel-size 0.05 --samples 20000 -o " + dir.file("r.json"),
                                &out, &err),
            0)
      << err;
  nlohmann::json j = readJson(dir.file("r.json"));
  EXPECT_LT(j["chamfer"]["max"].get<double>(), 2e-3);
  EXPECT_EQ(j["scale_b"], 0.5);
  EXPECT_FALSE(j.contains("scale_a"));
  // Unscaled, the spheres are their radii apart (20 voxels).
  ASSERT_EQ(testing::runCommand(kEval + " --a " + dir.file("small.ply") + " --b " + dir.file("big.ply") +
                                    " --voxel-size 0.05 --samples 20000 -o " + dir.file("r.json"),
                                &out, &err),
            0)
      << err;
  EXPECT_NEAR(readJson(dir.file("r.json"))["chamfer"]["mean_voxels"].get<double>(), 20.0, 0.1);
  ASSERT_EQ(testing::runCommand(kEval + " --a " + dir.file("big.vdb") + " --scale-a 0.5 -o " + dir.file("r.json"),
                                &out, &err),
            0)
      << err;
  j = readJson(dir.file("r.json"));
  EXPECT_NEAR(j["voxel_size"].get<double>(), 0.05, 1e-9);
  EXPECT_NEAR(j["a"]["volume"].get<double>(), 4.18879, 0.05);
  // Normalised: a sphere moved and doubled is the same unit-height sphere.
  writeSphere(dir.file("moved.ply"), {5, -3, 1}, 2.0);
  ASSERT_EQ(testing::runCommand(kEval + " --a " + dir.file("small.ply") + " --b " + dir.file("moved.ply") +
                                    " --normalise --samples 20000 -o " + dir.file("r.json"),
                                &out, &err),
            0)
      << err;
  j = readJson(dir.file("r.json"));
  EXPECT_LT(j["chamfer"]["max"].get<double>(), 1e-3);
  EXPECT_NEAR(j["a"]["volume"].get<double>(), 4.18879 / 8, 0.01);  // radius 1/2
  EXPECT_EQ(testing::runCommand(kEval + " --a " + dir.file("small.ply") + " --scale-a 0", &out, &err), 2);
  EXPECT_NE(err.find("--scale-a"), std::string::npos) << err;
}

// A body and a speck beside it: both solid pieces, but only the body encloses a voxel.
TEST(EvalCli, CountsTheSolidPiecesOfAVoxelOrMore) {
  testing::TempDir dir;
  PlyMesh m;
  testing::icosphere({0, 0, 0}, 1.0, 5, &m.positions, &m.triangles);
  std::vector<Vec3> speck;
  std::vector<std::array<int, 3>> tris;
  testing::icosphere({3, 0, 0}, 0.04, 3, &speck, &tris);  // 2.7e-4 against a voxel's 1e-3
  const int base = static_cast<int>(m.positions.size());
  m.positions.insert(m.positions.end(), speck.begin(), speck.end());
  for (auto t : tris) m.triangles.push_back({base + t[0], base + t[1], base + t[2]});
  writePly(dir.file("two.ply"), m, "body and speck");
  std::string out, err;
  ASSERT_EQ(testing::runCommand(kEval + " --a " + dir.file("two.ply") + " --voxel-size 0.1 -o " +
                                    dir.file("r.json"),
                                &out, &err),
            0)
      << err;
  nlohmann::json j = readJson(dir.file("r.json"));
  EXPECT_EQ(j["a"]["solid_components"], 2);
  EXPECT_EQ(j["a"]["solid_components_of_a_voxel"], 1);
  EXPECT_NE(out.find("of a voxel or more"), std::string::npos) << out;
}

TEST(EvalCli, LevelSetAgainstMeshUsesTheGridsVoxels) {
  testing::TempDir dir;
  writeSphereLevelSet(dir.file("s.vdb"), 0.8, 0.04);
  writeSphere(dir.file("m.ply"), {0, 0, 0}, 0.8);
  writeSphere(dir.file("big.ply"), {0, 0, 0}, 1.0);
  std::string out, err;
  ASSERT_EQ(testing::runCommand(kEval + " --a " + dir.file("s.vdb") + " --b " + dir.file("m.ply") +
                                    " --samples 20000 -o " + dir.file("r.json"),
                                &out, &err),
            0)
      << err;
  nlohmann::json j = readJson(dir.file("r.json"));
  EXPECT_EQ(j["voxel_size_from"], dir.file("s.vdb"));
  EXPECT_NEAR(j["voxel_size"].get<double>(), 0.04, 1e-9);
  // The meshed zero crossing lies within a tenth of a voxel of the true sphere.
  EXPECT_LT(j["chamfer"]["p95_voxels"].get<double>(), 0.1);
  EXPECT_EQ(j["a"]["solid_components"], 1);
  // Concentric spheres 0.2 apart: 5 voxels of the level set.
  ASSERT_EQ(
      testing::runCommand(kEval + " --a " + dir.file("s.vdb") + " --b " + dir.file("big.ply") +
                              " --samples 20000 -o " + dir.file("r.json"),
                          &out, &err),
      0)
      << err;
  j = readJson(dir.file("r.json"));
  EXPECT_NEAR(j["chamfer"]["mean_voxels"].get<double>(), 5.0, 0.1);
  EXPECT_NEAR(j["chamfer"]["p95_voxels"].get<double>(), 5.0, 0.15);
}

TEST(EvalCli, CorrespondenceAgainstLabelsAndSilhouettes) {
  testing::TempDir dir;
  testing::writeText(dir.file("c.json"), R"({"format": "charmix.correspondence/1",
    "source": {"name": "a", "file": "a/rig.json", "bones": 2},
    "target": {"name": "b", "file": "b/rig.json", "bones": 2},
    "pairs": [{"kind": "one_to_one", "source": ["x1"], "target": ["y1"]},
              {"kind": "one_to_one", "source": ["x2"], "target": ["y2"]}]})");
  testing::writeText(dir.file("l.json"),
                     R"({"format": "charmix.correspondence-labels/1", "source": "a", "target": "b",
    "source_groups": {"one": {"bones": ["x1"], "accept": ["one"]}, "two": {"bones": ["x2"], "accept": ["one"]}},
    "target_groups": {"one": {"bones": ["y1", "y2"], "accept": ["one"]}}})");
  std::string out, err;
  ASSERT_EQ(testing::runCommand(kEval + " --correspondence " + dir.file("c.json") + " --labels " +
                                    dir.file("l.json") + " -o " + dir.file("r.json"),
                                &out, &err),
            0)
      << err;
  nlohmann::json j = readJson(dir.file("r.json"));
  // x1, y1 and x2 (group "two" accepts "one", where y2 lies) are right; y2's partner x2
  // lies in "two", which the target's "one" does not accept: wrong.
  EXPECT_EQ(j["correspondence"]["bones"], 4);
  EXPECT_EQ(j["correspondence"]["bones_right"], 3);
  EXPECT_EQ(j["correspondence"]["fully_right"], false);
  EXPECT_EQ(j["correspondence"]["wrong"][0], "dst:y2 -> x2");
  EXPECT_NE(out.find("3/4"), std::string::npos) << out;

  // Two frames whose alphas overlap in half of each 8x8 square: IoU 32 / 96.
  for (int shift : {0, 4}) {
    ExrFrame f;
    f.width = 32;
    f.height = 16;
    const size_t n = size_t(f.width) * f.height;
    f.rgba.assign(4 * n, 0.f);
    f.depth.assign(n, 1.f);
    f.normal.assign(3 * n, 0.f);
    f.partId.assign(n, -1.f);
    f.shadow.assign(n, 0.f);
    for (int y = 4; y < 12; ++y)
      for (int x = 4 + shift; x < 12 + shift; ++x) f.rgba[4 * (size_t(y) * f.width + x) + 3] = 1.f;
    writeExr(dir.file("f" + std::to_string(shift) + ".exr"), f);
  }
  ASSERT_EQ(testing::runCommand(kEval + " --alpha-a " + dir.file("f0.exr") + " --alpha-b " +
                                    dir.file("f4.exr") + " -o " + dir.file("r.json"),
                                &out, &err),
            0)
      << err;
  j = readJson(dir.file("r.json"));
  EXPECT_DOUBLE_EQ(j["silhouette"]["iou"].get<double>(), 32.0 / 96.0);
  EXPECT_EQ(j["silhouette"]["union"], 96);
}

TEST(EvalCli, BadInputExitsTwoNamingFileAndFieldAndWritesNothing) {
  testing::TempDir dir;
  writeSphere(dir.file("a.ply"), {0, 0, 0}, 1.0);
  testing::writeText(dir.file("broken.ply"),
                     "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n1\n");
  testing::writeText(dir.file("c.json"), R"({"format": "charmix.correspondence/1",
    "source": {"name": "a", "file": "a/rig.json", "bones": 1},
    "target": {"name": "b", "file": "b/rig.json", "bones": 1},
    "pairs": [{"kind": "one_to_one", "source": ["x1"], "target": ["y1"]}]})");
  testing::writeText(dir.file("typo.json"),
                     R"({"format": "charmix.correspondence-labels/1", "source": "a", "target": "b",
    "source_groups": {"one": {"bones": ["x1"], "accept": ["one"]}},
    "target_groups": {"one": {"bones": ["y1", "y9"], "accept": ["one"]}}})");
  testing::writeText(dir.file("noformat.json"), R"({"source": "a"})");
  const std::string r = " -o " + dir.file("r.json");
  struct Case {
    std::string args, mustName;
  } cases[] = {
      {"--a " + dir.file("missing.ply"), "missing.ply"},
      {"--a " + dir.file("a.ply") + " --b " + dir.file("broken.ply"), "broken.ply"},
      {"--a " + dir.file("c.json"), "c.json"},
      {"--correspondence " + dir.file("c.json") + " --labels " + dir.file("typo.json"),
       "target_groups.one.bones[1]"},
      {"--correspondence " + dir.file("c.json") + " --labels " + dir.file("noformat.json"),
       "format"},
      {"--b " + dir.file("a.ply"), "--b needs --a"},
      {"--a " + dir.file("a.ply") + " --samples 0", "--samples"},
      {"", "nothing to measure"},
  };
  for (const Case& c : cases) {
    std::string err;
    EXPECT_EQ(testing::runCommand(kEval + " " + c.args + r, nullptr, &err), 2) << c.args;
    EXPECT_NE(err.find(c.mustName), std::string::npos) << c.args << ": " << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << "one line: " << err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("r.json"))) << c.args;
  }
  // A file charmix did not write is not replaced without --force (exit 4).
  testing::writeText(dir.file("mine.json"), "{}");
  std::string err;
  EXPECT_EQ(
      testing::runCommand(kEval + " --a " + dir.file("a.ply") + " -o " + dir.file("mine.json"),
                          nullptr, &err),
      4);
  EXPECT_EQ(testing::readText(dir.file("mine.json")), "{}");
  EXPECT_EQ(testing::runCommand(
                kEval + " --a " + dir.file("a.ply") + " --force -o " + dir.file("mine.json"),
                nullptr, &err),
            0);
}

}  // namespace
}  // namespace charmix
