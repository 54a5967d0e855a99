// Baselines on a real pair (fox -> CesiumMan, centimetres against metres) and the command line.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "baseline/baseline.h"
#include "baseline/whole_character.h"
#include "io/ply.h"
#include "testkit/pair_fixture.h"
#include "testkit/temp_dir.h"
#include "voxelize/triangle_bvh.h"
#include "voxelize/voxelize.h"

namespace charmix {
namespace {

double p95(std::vector<double> d) {
  std::sort(d.begin(), d.end());
  return d[static_cast<size_t>(0.95 * (d.size() - 1))];
}

/// The fox and CesiumMan segmented and voxelized (parts.vdb beside each rig.json) once.
testing::SegmentedPair& voxelizedPair() {
  static testing::SegmentedPair* p = [] {
    testing::SegmentedPair* pair = &testing::foxToMan();
    for (const std::string& rig : {pair->sourceRig, pair->targetRig}) {
      VoxelizeSettings v;
      v.rigPath = rig;
      v.outputPath = rig.substr(0, rig.rfind('/')) + "/parts.vdb";
      v.resolution = 64;
      v.force = true;
      runVoxelize(v);
    }
    return pair;
  }();
  return *p;
}

/// p95 distances in `voxel` units: output vertices to the character's whole-body field
/// (`outToRef`) and the reference mesh's vertices to the output mesh (`refToOut`).
struct Endpoint {
  double outToRef = 0, refToOut = 0;
  double symmetric() const { return std::max(outToRef, refToOut); }
};
Endpoint endpointP95(const PlyMesh& out, const WholeCharacter& c, const PlyMesh& ref, double voxel) {
  std::vector<double> a, b;
  for (const Vec3& v : out.positions) a.push_back(std::abs(c.value(v)) / voxel);
  TriangleBvh bvh(out.positions, out.triangles);
  for (const Vec3& v : ref.positions) b.push_back(bvh.distance(v) / voxel);
  return {p95(a), p95(b)};
}

TEST(BaselinesRealPair, EveryMethodKeepsItsEndpoints) {
  testing::SegmentedPair& p = voxelizedPair();
  const std::string dir = p.dir.path();
  const std::string src = p.sourceRig.substr(0, p.sourceRig.rfind('/'));
  const std::string dst = p.targetRig.substr(0, p.targetRig.rfind('/'));
  WholeCharacter fox = WholeCharacter::load(src, 64), man = WholeCharacter::load(dst, 64);
  PlyMesh ref[2];
  for (int e = 0; e < 2; ++e) {
    BaselineSettings s;
    s.method = "reference";
    s.source = e == 0 ? src : dst;
    s.outputPath = dir + "/ref" + std::to_string(e) + ".vdb";
    s.meshPath = dir + "/ref" + std::to_string(e) + ".ply";
    s.force = true;
    runBaseline(s);
    ref[e] = readPly(s.meshPath);
  }
  for (const char* method : {"sdf-lerp", "levelset-morph", "conv-wasserstein"})
    for (double t : {0.0, 1.0}) {
      BaselineSettings s;
      s.method = method;
      s.source = src;
      s.target = dst;
      s.t = t;
      s.resolution = 48;
      s.sigma = 0.5;  // conv-wasserstein: the entropic blur erodes parts thinner than ~2 sigma
      s.outputPath = dir + "/" + method + ".vdb";
      s.meshPath = dir + "/" + method + ".ply";
      s.force = true;
      BaselineResult r = runBaseline(s);
      PlyMesh m = readPly(s.meshPath);
      const WholeCharacter& c = t == 0 ? fox : man;
      Endpoint d = endpointP95(m, c, ref[t == 0 ? 0 : 1], r.voxelSize);
      std::printf("[ endpoint ] %s t=%g: p95 out->ref %.3f, ref->out %.3f voxels (voxel %.4g), %zu triangles, "
                  "%d iterations, %.2f s\n",
                  method, t, d.outToRef, d.refToOut, r.voxelSize, m.triangles.size(), r.iterations, r.seconds);
      EXPECT_GT(m.triangles.size(), 1000u);
      // levelset-morph stalls short of CesiumMan's arms and neck; past the share of the way
      // the front covered, a lerp into the target finishes it, so t = 1 is the target.
      EXPECT_LE(d.symmetric(), 1.5) << method << " t=" << t;
    }
}

TEST(BaselinesRealPair, HorseIntoCowKeepsBothEndpoints) {
  // The pair where conv-wasserstein lost the horse's legs at t = 0 (sharpened only to the
  // larger cow's entropy): each endpoint is now sharpened to its own input's.
  testing::TempDir dir;
  const std::string chars = std::string(CHARMIX_TEST_DATA) + "/characters";
  std::string side[2];
  for (int e = 0; e < 2; ++e) {
    side[e] = dir.file(e == 0 ? "horse" : "cow");
    testing::segmentAndVoxelize(chars + (e == 0 ? "/quaternius_horse/Horse.gltf" : "/quaternius_cow/Cow.gltf"),
                                side[e]);
  }
  WholeCharacter whole[2] = {WholeCharacter::load(side[0], 128), WholeCharacter::load(side[1], 128)};
  PlyMesh ref[2];
  for (int e = 0; e < 2; ++e) {
    BaselineSettings s;
    s.method = "reference";
    s.source = side[e];
    s.outputPath = dir.file("ref" + std::to_string(e) + ".vdb");
    s.meshPath = dir.file("ref" + std::to_string(e) + ".ply");
    runBaseline(s);
    ref[e] = readPly(s.meshPath);
  }
  for (const char* method : {"levelset-morph", "conv-wasserstein"})
    for (double t : {0.0, 1.0}) {
      BaselineSettings s;
      s.method = method;
      s.source = side[0];
      s.target = side[1];
      s.t = t;
      s.resolution = std::string(method) == "conv-wasserstein" ? 32 : 40;  // scripts/compare-baselines' lattices
      s.sigma = 0.5;
      s.iterations = 40;
      s.outputPath = dir.file(std::string(method) + ".vdb");
      s.meshPath = dir.file(std::string(method) + ".ply");
      s.force = true;
      BaselineResult r = runBaseline(s);
      Endpoint d = endpointP95(readPly(s.meshPath), whole[t == 0 ? 0 : 1], ref[t == 0 ? 0 : 1], r.voxelSize);
      std::printf("[ endpoint ] horse->cow %s t=%g: p95 out->ref %.3f, ref->out %.3f voxels, %.2f s\n", method, t,
                  d.outToRef, d.refToOut, r.seconds);
      EXPECT_LE(d.symmetric(), 1.5) << method << " t=" << t;
    }
}

TEST(BaselineBadInput, FlagsFilesAndOutputsAreChecked) {
  testing::TempDir d;
  const std::string bin = std::string(CHARMIX_BIN_DIR) + "/charmix-baseline ";
  std::string err;
  EXPECT_EQ(testing::runCommand(bin + "--help", nullptr, nullptr), 0);
  EXPECT_EQ(testing::runCommand(bin + "--source a --target b -o " + d.file("x.vdb"), nullptr, &err), 2);
  EXPECT_NE(err.find("--method"), std::string::npos) << err;
  EXPECT_EQ(testing::runCommand(bin + "--method magic --source a --target b -o " + d.file("x.vdb"), nullptr, &err), 2);
  EXPECT_NE(err.find("magic"), std::string::npos) << err;
  EXPECT_EQ(testing::runCommand(bin + "--method sdf-lerp --source a --target b --t 2 -o " + d.file("x.vdb"), nullptr, &err), 2);
  EXPECT_NE(err.find("--t"), std::string::npos) << err;
  EXPECT_EQ(testing::runCommand(bin + "--method sdf-lerp --source " + d.file("none.glb") + " --target b -o " +
                                    d.file("x.vdb"), nullptr, &err), 2);
  EXPECT_NE(err.find("none.glb"), std::string::npos) << err;
  EXPECT_EQ(testing::runCommand(bin + "--method reference --source a --target b -o " + d.file("x.vdb"), nullptr, &err), 2);
  EXPECT_NE(err.find("--target"), std::string::npos) << err;
  testing::writeText(d.file("notes.txt"), "{}\n");
  EXPECT_EQ(testing::runCommand(bin + "--method sdf-lerp --source " + d.file("notes.txt") + " --target b -o " +
                                    d.file("x.vdb"), nullptr, &err), 2);
  EXPECT_NE(err.find("notes.txt"), std::string::npos) << err;
  // A file charmix did not write is not replaced without --force.
  testing::SegmentedPair& p = voxelizedPair();
  testing::writeText(d.file("mine.vdb"), "not a level set");
  EXPECT_EQ(testing::runCommand(bin + "--method sdf-lerp --resolution 24 --source " + p.sourceRig + " --target " +
                                    p.targetRig + " -o " + d.file("mine.vdb"), nullptr, &err), 4);
  EXPECT_NE(err.find("mine.vdb"), std::string::npos) << err;
  EXPECT_EQ(testing::readText(d.file("mine.vdb")), "not a level set");
  EXPECT_EQ(testing::runCommand(bin + "--method sdf-lerp --resolution 24 --force --quiet --source " + p.sourceRig +
                                    " --target " + p.targetRig + " -o " + d.file("mine.vdb"), nullptr, &err), 0) << err;
}

}  // namespace
}  // namespace charmix
