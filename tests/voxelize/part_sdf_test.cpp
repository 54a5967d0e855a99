// Part fields on procedural characters whose distances are known exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "core/palette.h"
#include "core/rig_builder.h"
#include "io/character_reader.h"
#include "io/ply.h"
#include "io/rig_json.h"
#include "segment/segment.h"
#include "testkit/pair_fixture.h"
#include "testkit/procedural_gltf.h"
#include "testkit/procedural_mesh.h"
#include "testkit/temp_dir.h"
#include "voxelize/part_mesh.h"
#include "voxelize/triangle_bvh.h"
#include "voxelize/voxelize.h"
#include "voxelize_fixture.h"

namespace charmix {
namespace {

using testing::icosphere;

/// Writes a one-bone sphere character (rig.json + rest.ply) and voxelizes it.
struct SphereCase {
  testing::TempDir dir;
  double radius = 1.0, h = 0;
  PartFieldSet set;
  SphereCase() : set(make()) {}
  PartFieldSet make() {
    Character ch;
    ch.name = "sphere";
    ch.source.file = "procedural";
    ch.source.format = "procedural";
    Bone b;
    b.name = "ball";
    b.head = {0, -radius, 0};
    ch.skeleton.bones.push_back(b);
    icosphere({0, 0, 0}, radius, 4, &ch.mesh.positions, &ch.mesh.triangles);
    SkinInfluences inf;
    inf.bone[0] = 0;
    inf.weight[0] = 1;
    ch.mesh.influences.assign(ch.mesh.positions.size(), inf);
    completeRig(ch);
    PlyMesh ply;
    ply.positions = ch.mesh.positions;
    ply.triangles = ch.mesh.triangles;
    ply.labels = ch.mesh.labels;
    writePly(dir.file("rest.ply"), ply, "sphere");
    writeRigJson(dir.file("rig.json"), makeRigFile(ch, "rest.ply"));
    VoxelizeSettings s;
    s.rigPath = dir.file("rig.json");
    s.outputPath = dir.file("parts.vdb");
    VoxelizeResult r = runVoxelize(s);
    h = r.voxelSize;
    return PartFieldSet::read(s.outputPath);
  }
};

/// Built once for all sphere tests (voxelizing it takes a few seconds), and removed at
/// the test binary's exit.
const SphereCase& sphere() {
  static SphereCase sc;
  return sc;
}

TEST(PartSdf, SphereDistancesInsideTheBandAreExact) {
  const SphereCase& sc = sphere();
  ASSERT_EQ(sc.set.parts().size(), 1u);
  const double h = sc.h;
  for (Vec3 dir : {Vec3{1, 0, 0}, normalize(Vec3{1, 1, 1}), normalize(Vec3{-0.3, 0.2, -1})})
    for (double off : {-2.0, -0.5, 0.0, 0.7, 2.5}) {
      double v = sc.set.sampleWorld(0, dir * (sc.radius + off * h));
      EXPECT_NEAR(v / h, off, 0.1) << off;
    }
}

// Bounding-box mapping samples parts well outside their surface: 10 voxels out must read
// 10 voxels, not a clamped background.
TEST(PartSdf, SphereTenVoxelsOutsideReadsTenVoxels) {
  const SphereCase& sc = sphere();
  const double h = sc.h;
  for (Vec3 dir : {Vec3{0, 1, 0}, normalize(Vec3{1, -1, 1}), normalize(Vec3{0.2, 0.1, 1})}) {
    EXPECT_NEAR(sc.set.sampleWorld(0, dir * (sc.radius + 10 * h)) / h, 10, 0.5);
    EXPECT_NEAR(sc.set.sampleWorld(0, dir * (sc.radius - 10 * h)) / h, -10, 0.5);
  }
  // Far beyond the stored region: still positive and growing.
  double a = sc.set.sampleWorld(0, {sc.radius * 3, 0, 0});
  double b = sc.set.sampleWorld(0, {sc.radius * 6, 0, 0});
  EXPECT_GT(a, 10 * h);
  EXPECT_GT(b, a);
}

TEST(PartSdf, GridMetadataAndTransformMapWorldIntoThePart) {
  const SphereCase& sc = sphere();
  const auto& p = sc.set.parts()[0];
  EXPECT_EQ(p.bone, "ball");
  EXPECT_EQ(sc.set.info().resolution, 128);
  EXPECT_NEAR(sc.h, 2.0 / 128, 1e-12);  // 128 voxels across the largest extent
  EXPECT_NEAR(p.head.y, -sc.radius, 1e-9);
  EXPECT_FALSE(p.part.empty());
  EXPECT_NEAR(p.part.max.y, 2 * sc.radius, 1e-6);  // bone runs up through the sphere
}

TEST(PartSdf, BonesWithoutGeometryGetNoGrid) {
  testing::TempDir dir;
  testing::writeProceduralGltf(testing::branchingBiped(), dir.file("b.gltf"));
  testing::Voxelized v = testing::segmentAndVoxelize(dir.file("b.gltf"), dir.file("out"));
  const SegmentResult& sr = v.segment;
  EXPECT_EQ(v.voxelize.grids, 6);
  EXPECT_EQ(v.voxelize.partsWithoutGeometry, 1);
  PartFieldSet set = PartFieldSet::read(v.parts);
  EXPECT_EQ(set.find("neck_end"), -1);
  ASSERT_EQ(set.info().bonesWithoutGeometry.size(), 1u);
  EXPECT_EQ(set.info().bonesWithoutGeometry[0], "neck_end");
  // Each box part is negative at its own centre and positive far away.
  for (const char* b : {"root", "chest", "armL", "handL", "armR"}) {
    int i = set.find(b);
    ASSERT_GE(i, 0) << b;
    const Bone& bone = sr.character.skeleton.bones[sr.character.skeleton.find(b)];
    EXPECT_LT(set.sampleWorld(i, (bone.head + bone.tail) * 0.5), 0) << b;
    EXPECT_GT(set.sampleWorld(i, {50, 50, 50}), 0) << b;
  }
}

// The blend skips bones whose lower bound is already above what it needs: the bound must
// never exceed the sample, and should be close to it away from the surface.
TEST(PartSdf, LowerBoundNeverExceedsTheSample) {
  const SphereCase& sc = sphere();
  const double h = sc.h;
  // Bone-local: the bone's head is at the sphere's bottom, its centre 1 up along y.
  const Vec3 centre{0, sc.radius, 0};
  int below = 0, tight = 0, samples = 0;
  for (int i = -40; i <= 40; i += 3)
    for (int j = -40; j <= 40; j += 3)
      for (int k = -40; k <= 40; k += 3) {
        const Vec3 q = centre + Vec3{double(i), double(j), double(k)} * (0.07 * sc.radius) +
                       Vec3{0.013, 0.027, 0.005};
        const double v = sc.set.sampleLocal(0, q), low = sc.set.lowerBoundLocal(0, q);
        ++samples;
        below += low <= v;
        tight += v - low < 6 * h;  // a 4-voxel block about a 1-Lipschitz field
      }
  EXPECT_EQ(below, samples);
  EXPECT_GT(tight, samples * 9 / 10);
}

TEST(PartMesh, OpenTubeIsCappedIntoAClosedSolid) {
  // An open cylinder (no end caps): two boundary loops.
  std::vector<Vec3> p;
  std::vector<std::array<int, 3>> t;
  const int n = 16;
  for (int ring = 0; ring < 2; ++ring)
    for (int i = 0; i < n; ++i)
      p.push_back({std::cos(2 * M_PI * i / n), ring * 2.0, std::sin(2 * M_PI * i / n)});
  for (int i = 0; i < n; ++i) {
    int a = i, b = (i + 1) % n, c = n + i, d = n + (i + 1) % n;
    t.push_back({a, c, b});
    t.push_back({b, c, d});
  }
  std::vector<int> labels(p.size(), 0);
  std::vector<PartMesh> parts = buildPartMeshes(p, t, labels, 1, 1e-9);
  ASSERT_EQ(parts.size(), 1u);
  EXPECT_EQ(parts[0].boundaryLoops, 2);
  EXPECT_EQ(parts[0].patchTriangles, 2 * n);
  EXPECT_EQ(parts[0].triangles.size(), size_t(4 * n));
  TriangleBvh open(p, t), closed(parts[0].positions, parts[0].triangles);
  // Inside near an open end the open tube's winding number is fractional; capped, it is 1.
  EXPECT_LT(open.windingNumber({0, 1.95, 0}), 0.6);
  EXPECT_NEAR(closed.windingNumber({0, 1.95, 0}), 1.0, 1e-6);
  EXPECT_NEAR(closed.windingNumber({0, 2.05, 0}), 0.0, 1e-6);
  EXPECT_NEAR(closed.distance({0, 3, 0}), 1.0, 1e-9);
}

TEST(TriangleBvh, WindingNumberMatchesExactSumAndDistanceMatchesBruteForce) {
  std::vector<Vec3> p;
  std::vector<std::array<int, 3>> t;
  icosphere({0.1, 0.2, 0.3}, 1.0, 3, &p, &t);
  TriangleBvh bvh(p, t);
  for (Vec3 q : {Vec3{0, 0, 0}, Vec3{0.5, 0.5, 0.5}, Vec3{2, 0, 0}, Vec3{0.1, 1.15, 0.3}}) {
    double brute = 1e300;
    for (const auto& f : t) {
      // distance to a triangle's nearest point, by dense barycentric sampling bound
      TriangleBvh one(std::vector<Vec3>{p[f[0]], p[f[1]], p[f[2]]}, {{0, 1, 2}});
      brute = std::min(brute, one.distance(q));
    }
    EXPECT_NEAR(bvh.distance(q), brute, 1e-12);
    double exact = bvh.windingNumber(q, 1e9);  // beta huge: no far-field approximation
    // First-order dipoles at beta = 2 err by a few percent; the sign needs only < 0.5.
    EXPECT_NEAR(bvh.windingNumber(q), exact, 0.05);
    EXPECT_NEAR(exact, length(q - Vec3{0.1, 0.2, 0.3}) < 1 ? 1.0 : 0.0, 0.02);
  }
}

TEST(TriangleBvh, WindingNumberCountsWholeTurnsOfTheNearField) {
  // The near field's solid angles are summed as the argument of a product, whose whole
  // turns are counted: a sphere covered three times reads 3 inside, reversed -1, and
  // every value matches the sum of the triangles' own solid angles.
  std::vector<Vec3> p;
  std::vector<std::array<int, 3>> t;
  icosphere({0, 0, 0}, 1.0, 2, &p, &t);
  std::vector<std::array<int, 3>> thrice, reversed;
  for (int copy = 0; copy < 3; ++copy) thrice.insert(thrice.end(), t.begin(), t.end());
  for (const auto& f : t) reversed.push_back({f[0], f[2], f[1]});
  TriangleBvh three(p, thrice), back(p, reversed);
  auto bruteSum = [&](const std::vector<std::array<int, 3>>& tris, Vec3 q) {
    double sum = 0;
    for (const auto& f : tris) {
      Vec3 a = p[f[0]] - q, b = p[f[1]] - q, c = p[f[2]] - q;
      double la = length(a), lb = length(b), lc = length(c);
      sum += 2 * std::atan2(dot(a, cross(b, c)),
                            la * lb * lc + dot(a, b) * lc + dot(b, c) * la + dot(c, a) * lb);
    }
    return sum / (4 * M_PI);
  };
  for (Vec3 q : {Vec3{0, 0, 0}, Vec3{0.3, -0.5, 0.2}, Vec3{0, 0.99, 0}, Vec3{1.01, 0, 0}, Vec3{3, 1, 0}}) {
    const bool inside = length(q) < 0.95;  // the icosphere's faces lie within 5 % of r
    EXPECT_NEAR(three.windingNumber(q, 1e9), bruteSum(thrice, q), 1e-9);
    EXPECT_NEAR(back.windingNumber(q, 1e9), bruteSum(reversed, q), 1e-9);
    if (length(q) < 0.95 || length(q) > 1.05) {
      EXPECT_NEAR(three.windingNumber(q, 1e9), inside ? 3.0 : 0.0, 1e-9);
      EXPECT_NEAR(back.windingNumber(q, 1e9), inside ? -1.0 : 0.0, 1e-9);
    }
  }
}

}  // namespace
}  // namespace charmix
