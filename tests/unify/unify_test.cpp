#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "io/correspondence_json.h"
#include "io/gltf_reader.h"
#include "io/rig_json.h"
#include "segment/segment.h"
#include "testkit/pair_fixture.h"
#include "testkit/procedural_gltf.h"
#include "testkit/temp_dir.h"
#include "unify/unified_skeleton.h"
#include "unify/unify.h"

namespace charmix {
namespace {

using testing::TempDir;

using testing::foxToMan;

UnifiedFile unifyAt(const testing::SegmentedPair& p, double t) {
  UnifySettings s;
  s.correspondencePath = p.correspondence;
  s.t = t;
  return makeUnified(s);
}

/// World head and tail of a (piece of a) bone.
void refEnds(const Skeleton& sk, const BoneRef& r, Vec3* head, Vec3* tail) {
  const Bone& b = sk.bones[r.bone];
  *head = b.head + b.frame.col(1) * (b.length * r.from);
  *tail = b.head + b.frame.col(1) * (b.length * r.to);
}

/// Where the unified skeleton disagrees with one character's hierarchy, or "": every
/// unified bone holding the first piece of a bone b hangs (through unified bones without
/// that side) from one that holds the nearest ancestor of b the unified skeleton covers.
std::string sideHierarchyBreak(const UnifiedSkeleton& U, const Skeleton& sk, bool sourceSide) {
  auto ref = [&](const UnifiedBone& k) -> const BoneRef& { return sourceSide ? k.source : k.target; };
  std::vector<char> covered(sk.size(), 0);
  for (const UnifiedBone& k : U.bones)
    if (!ref(k).empty()) covered[ref(k).bone] = 1;
  for (const UnifiedBone& k : U.bones) {
    const BoneRef& r = ref(k);
    if (r.empty() || r.from > 0) continue;
    int want = sk.bones[r.bone].parent;
    while (want >= 0 && !covered[want]) want = sk.bones[want].parent;
    int got = -1;
    for (int p = k.parent; p >= 0 && got < 0; p = U.bones[p].parent)
      if (!ref(U.bones[p]).empty()) got = ref(U.bones[p]).bone;
    if (got != want)
      return k.name + " hangs from " + (got >= 0 ? sk.bones[got].name : "nothing") + ", its bone from " +
             (want >= 0 ? sk.bones[want].name : "nothing");
  }
  return "";
}

// Both characters' hierarchies hold in the unified skeleton, also where a limb hangs from
// the middle of a chain against a single bone: the llama's Body against the Quaternius
// knight's Body, Hips, Abdomen, Torso, whose legs hang from Body (they once hung from the
// Torso piece, the end of the llama's split Body, and swung with the spine). With the
// repairs the llama's Shoulders are void between its Body and the Neck paired with the
// knight's: the Neck hangs from them, not beside them from the Torso piece.
TEST(UnifiedSkeleton, BothHierarchiesHoldInTheUnifiedSkeleton) {
  const std::pair<const char*, const char*> pairs[] = {
      {"quaternius_llama/Llama.gltf", "quaternius_knight/KnightCharacter.gltf"},
      {"quaternius_knight/KnightCharacter.gltf", "quaternius_llama/Llama.gltf"},
      {"fox/Fox.glb", "cesium_man/CesiumMan.glb"}};
  for (auto [a, b] : pairs) {
    std::unique_ptr<testing::SegmentedPair> p = testing::makeSegmentedPair(a, b);
    UnifiedFile u = unifyAt(*p, 0.5);
    EXPECT_EQ(sideHierarchyBreak(u.skeleton, readRigJson(p->sourceRig).skeleton, true), "") << a << " -> " << b;
    EXPECT_EQ(sideHierarchyBreak(u.skeleton, readRigJson(p->targetRig).skeleton, false), "") << a << " -> " << b;
  }
}

void expectEndpointsOnCharacters(const testing::SegmentedPair& p) {
  RigFile src = readRigJson(p.sourceRig), dst = readRigJson(p.targetRig);
  UnifiedFile u0 = unifyAt(p, 0), u1 = unifyAt(p, 1);
  int checked = 0;
  for (size_t i = 0; i < u0.skeleton.bones.size(); ++i) {
    const UnifiedBone& a = u0.skeleton.bones[i];
    const UnifiedBone& b = u1.skeleton.bones[i];
    if (a.type == UnifiedType::Virtual) continue;
    Vec3 h, t;
    refEnds(src.skeleton, a.source, &h, &t);
    EXPECT_LE(length(a.head - h), 1e-5 * src.height) << a.name;
    EXPECT_LE(length(a.tail - t), 1e-5 * src.height) << a.name;
    refEnds(dst.skeleton, b.target, &h, &t);
    EXPECT_LE(length(b.head - h), 1e-5 * dst.height) << b.name;
    EXPECT_LE(length(b.tail - t), 1e-5 * dst.height) << b.name;
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

TEST(Unify, TopologyIsTheSameForEveryT) {
  const auto& p = foxToMan();
  UnifiedFile ref = unifyAt(p, 0);
  RigFile src = readRigJson(p.sourceRig), dst = readRigJson(p.targetRig);
  // Every bone of both characters is referenced.
  std::vector<int> srcUse(src.skeleton.size(), 0), dstUse(dst.skeleton.size(), 0);
  for (const UnifiedBone& k : ref.skeleton.bones) {
    if (!k.source.empty()) srcUse[k.source.bone]++;
    if (!k.target.empty()) dstUse[k.target.bone]++;
  }
  for (int u : srcUse) EXPECT_GE(u, 1);
  for (int u : dstUse) EXPECT_GE(u, 1);
  for (int i = 1; i <= 100; ++i) {
    UnifiedFile u = unifyAt(p, i / 100.0);
    ASSERT_EQ(u.skeleton.bones.size(), ref.skeleton.bones.size());
    for (size_t b = 0; b < u.skeleton.bones.size(); ++b) {
      EXPECT_EQ(u.skeleton.bones[b].name, ref.skeleton.bones[b].name);
      EXPECT_EQ(u.skeleton.bones[b].parent, ref.skeleton.bones[b].parent);
      EXPECT_EQ(u.skeleton.bones[b].type, ref.skeleton.bones[b].type);
    }
  }
  for (size_t b = 0; b < ref.skeleton.bones.size(); ++b)
    if (ref.skeleton.bones[b].parent >= 0) {
      EXPECT_LT(ref.skeleton.bones[b].parent, int(b));
    }
}

TEST(Unify, EndpointsSitOnSourceAtZeroAndTargetAtOne) { expectEndpointsOnCharacters(foxToMan()); }

TEST(Unify, VirtualBonesShrinkAwayOnTheMissingSide) {
  UnifiedFile u0 = unifyAt(foxToMan(), 0), u1 = unifyAt(foxToMan(), 1);
  int virtuals = 0;
  for (size_t i = 0; i < u0.skeleton.bones.size(); ++i) {
    const UnifiedBone& a = u0.skeleton.bones[i];
    if (a.type != UnifiedType::Virtual) continue;
    ++virtuals;
    EXPECT_NEAR(u1.skeleton.bones[i].length, 0, 1e-9) << a.name;  // fox-only: gone at t=1
    Vec3 e = u1.skeleton.bones[i].box.extents();
    EXPECT_NEAR(e.x + e.y + e.z, 0, 1e-9) << a.name;
  }
  EXPECT_GE(virtuals, 3);  // at least the fox's three tail bones
}

// A chain of three against a two-bone character: the correspondence is written by hand so
// the 1-to-many pair is known exactly.
TEST(Unify, LooseBonesSplitTheSingleBoneInProportion) {
  std::unique_ptr<testing::SegmentedPair> pair = testing::makeChainAgainstSingleBone(false);
  testing::SegmentedPair& p = *pair;
  UnifiedFile u1 = unifyAt(p, 1);
  ASSERT_EQ(u1.skeleton.bones.size(), 3u);
  const UnifiedBone& k1 = u1.skeleton.bones[1];
  const UnifiedBone& k2 = u1.skeleton.bones[2];
  EXPECT_EQ(k1.type, UnifiedType::Loose);
  EXPECT_EQ(k1.name, "j1");
  EXPECT_EQ(k2.parent, 1);
  // b (1.6 long) split 1.0 : 0.6 like j1 : j2.
  EXPECT_NEAR(k1.target.to, 0.625, 1e-6);  // float positions in the glTF
  EXPECT_NEAR(k1.head.y, 1.0, 1e-6);
  EXPECT_NEAR(k1.tail.y, 2.0, 1e-6);
  EXPECT_NEAR(k2.tail.y, 2.6, 1e-6);
  // b's box (y 0..1.6, radius 0.2) split along y likewise, each in its piece's frame.
  EXPECT_NEAR(k1.box.max.y - k1.box.min.y, 1.0, 1e-6);
  EXPECT_NEAR(k2.box.max.y - k2.box.min.y, 0.6, 1e-6);
  EXPECT_NEAR(k2.box.min.y, 0.0, 1e-6);
  EXPECT_NEAR(k1.box.max.x, 0.2, 1e-6);
  expectEndpointsOnCharacters(p);
}

TEST(Unify, ExportedRigReadsBackWithTheSameHierarchy) {
  const auto& p = foxToMan();
  TempDir d;
  UnifySettings s;
  s.correspondencePath = p.correspondence;
  s.t = 0.5;
  s.outputPath = d.file("unified.json");
  s.exportRig = d.file("rig.glb");
  UnifiedFile u = runUnify(s);
  Character rig = readGltfCharacter(s.exportRig);
  ASSERT_EQ(rig.skeleton.size(), static_cast<int>(u.skeleton.bones.size()));
  for (int i = 0; i < rig.skeleton.size(); ++i) {
    const Bone& b = rig.skeleton.bones[i];
    int k = u.skeleton.find(b.name);
    ASSERT_GE(k, 0) << b.name;
    const UnifiedBone& ub = u.skeleton.bones[k];
    EXPECT_EQ(b.parent >= 0 ? rig.skeleton.bones[b.parent].name : "", ub.parent >= 0 ? u.skeleton.bones[ub.parent].name : "");
    EXPECT_LE(length(b.head - ub.head), 1e-5 * readRigJson(p.sourceRig).height);
  }
  EXPECT_GT(rig.mesh.positions.size(), 8u * 10);
  // And the unified.json reads back identically.
  UnifiedFile back = readUnifiedJson(s.outputPath);
  ASSERT_EQ(back.skeleton.bones.size(), u.skeleton.bones.size());
  EXPECT_EQ(back.skeleton.bones[3].name, u.skeleton.bones[3].name);
  EXPECT_DOUBLE_EQ(back.skeleton.bones[3].head.x, u.skeleton.bones[3].head.x);
}

/// The repository root, from the test data folder.
std::string repoRoot() { return std::string(CHARMIX_TEST_DATA) + "/../.."; }

UnifiedFile exportRig(const testing::SegmentedPair& p, const TempDir& d) {
  UnifySettings s;
  s.correspondencePath = p.correspondence;
  s.t = 0.5;
  s.outputPath = d.file("unified.json");
  s.exportRig = d.file("rig.glb");
  return runUnify(s);
}

// The Khronos validator is installed by scripts/setup; without it this fails, not skips.
TEST(UnifyExport, RigPassesTheKhronosValidator) {
  TempDir d;
  exportRig(foxToMan(), d);
  std::string out, err;
  int code = testing::runCommand(repoRoot() + "/scripts/gltf-validate " + d.file("rig.glb"), &out, &err);
  EXPECT_EQ(code, 0) << out << err;
  EXPECT_NE(out.find("errors 0 warnings 0"), std::string::npos) << out << err;
}

// Headless Blender (installed by scripts/setup) imports the rig with the same bones,
// parents and heads; without Blender this fails, not skips.
TEST(UnifyExport, RigImportsInBlenderWithTheSameHierarchy) {
  TempDir d;
  UnifiedFile u = exportRig(foxToMan(), d);
  std::string out, err;
  int code = testing::runCommand("blender -b --factory-startup --python-exit-code 1 --python " +
                                     repoRoot() + "/scripts/blender-rig-check.py -- " +
                                     d.file("rig.glb") + " " + d.file("bones.json"),
                                 &out, &err);
  ASSERT_EQ(code, 0) << "blender missing or failed: " << err.substr(0, 2000);
  nlohmann::json j = nlohmann::json::parse(testing::readText(d.file("bones.json")));
  ASSERT_EQ(j["bones"].size(), u.skeleton.bones.size());
  const double h = readRigJson(foxToMan().sourceRig).height;
  for (const auto& b : j["bones"]) {
    int k = u.skeleton.find(b["name"].get<std::string>());
    ASSERT_GE(k, 0) << b["name"];
    const UnifiedBone& ub = u.skeleton.bones[k];
    std::string parent = ub.parent >= 0 ? u.skeleton.bones[ub.parent].name : "";
    EXPECT_EQ(b["parent"].is_null() ? "" : b["parent"].get<std::string>(), parent) << ub.name;
    Vec3 head{b["head"][0], b["head"][1], b["head"][2]};
    EXPECT_LE(length(head - ub.head), 1e-4 * h) << ub.name;
  }
  EXPECT_EQ(j["meshes"].size(), 1u);
}

TEST(UnifyBadInput, RejectsBadTAndIncompleteCorrespondence) {
  const auto& p = foxToMan();
  TempDir d;
  const std::string bin = std::string(CHARMIX_BIN_DIR) + "/charmix-unify ";
  std::string err;
  EXPECT_EQ(testing::runCommand(bin + p.correspondence + " --t 1.5 -o " + d.file("u.json"), nullptr, &err), 2);
  EXPECT_NE(err.find("--t"), std::string::npos) << err;
  Correspondence c = readCorrespondenceJson(p.correspondence);
  c.pairs.pop_back();  // a bone goes missing
  writeCorrespondenceJson(d.file("missing.json"), c);
  EXPECT_EQ(testing::runCommand(bin + d.file("missing.json") + " -o " + d.file("u.json"), nullptr, &err), 2);
  EXPECT_NE(err.find("missing.json"), std::string::npos) << err;
  c = readCorrespondenceJson(p.correspondence);
  for (CorrespondencePair& pair : c.pairs)  // a one-to-one pair, so its kind still fits
    if (pair.source.size() == 1 && pair.target.size() == 1) {
      pair.source = {"no_such_bone"};
      break;
    }
  writeCorrespondenceJson(d.file("unknown.json"), c);
  EXPECT_EQ(testing::runCommand(bin + d.file("unknown.json") + " -o " + d.file("u.json"), nullptr, &err), 2);
  EXPECT_NE(err.find("no_such_bone"), std::string::npos) << err;
  EXPECT_FALSE(std::ifstream(d.file("u.json")).good());
}

}  // namespace
}  // namespace charmix

namespace charmix {
namespace {

// A character against itself 100 times larger: the in-between's shape must be the
// character's own at every t (lerped at a common size), its size the lerped height.
TEST(UnifyScale, ACharacterAgainstItsScaledCopyKeepsItsShape) {
  TempDir d;
  testing::ProcCharacter big = testing::threeJointChain();
  // 100 times larger, and of another shape: the middle bone is 2.5 times as long.
  for (testing::ProcJoint& j : big.joints) j.local.translation = j.local.translation * 100;
  big.joints[2].local.translation.y = 250;
  big.parts = {{{0, 0, 0}, {0, 100, 0}, 10, 0, 0},
               {{0, 100, 0}, {0, 350, 0}, 10, 1, 0},
               {{0, 350, 0}, {0, 410, 0}, 10, 2, 0}};
  writeProceduralGltf(testing::threeJointChain(), d.file("small.gltf"));
  writeProceduralGltf(big, d.file("big.gltf"));
  for (const char* n : {"small", "big"}) {
    SegmentSettings s;
    s.input = d.file(std::string(n) + ".gltf");
    s.outputDir = d.file(n);
    s.preview = false;
    runSegment(s);
  }
  Correspondence c;
  c.source = {"small", d.file("small/rig.json"), 3};
  c.target = {"big", d.file("big/rig.json"), 3};
  c.pairs = {{"one_to_one", {"j0"}, {"j0"}, -1}, {"one_to_one", {"j1"}, {"j1"}, -1},
             {"one_to_one", {"j2"}, {"j2"}, -1}};
  writeCorrespondenceJson(d.file("corr.json"), c);
  RigFile small = readRigJson(d.file("small/rig.json")), large = readRigJson(d.file("big/rig.json"));
  ASSERT_NEAR(large.height / small.height, 410 / 2.6, 1e-3);
  for (double t : {0.0, 0.25, 0.5, 1.0}) {
    UnifySettings us;
    us.correspondencePath = d.file("corr.json");
    us.t = t;
    UnifiedSkeleton U = makeUnified(us).skeleton;
    // Shape: the lerp of the two shapes at unit height; size: the lerped height. A world
    // lerp would give lerp(small, large, t), dominated by the large one's shape.
    const double H = small.height + (large.height - small.height) * t;
    auto expected = [&](Vec3 a, Vec3 b) { return (a / small.height + (b / large.height - a / small.height) * t) * H; };
    ASSERT_EQ(U.bones.size(), 3u);
    for (int b = 0; b < 3; ++b) {
      const Bone& sb = small.skeleton.bones[b];
      const Bone& lb = large.skeleton.bones[b];
      EXPECT_NEAR(length(U.bones[b].head - expected(sb.head, lb.head)), 0, 1e-6 * H) << "t " << t << " bone " << b;
      EXPECT_NEAR(length(U.bones[b].tail - expected(sb.tail, lb.tail)), 0, 1e-6 * H) << "t " << t << " bone " << b;
      Vec3 lo = expected(sb.part.min, lb.part.min), hi = expected(sb.part.max, lb.part.max);
      for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(U.bones[b].box.min[a], lo[a], 1e-6 * H) << "t " << t << " bone " << b;
        EXPECT_NEAR(U.bones[b].box.max[a], hi[a], 1e-6 * H) << "t " << t << " bone " << b;
      }
    }
    if (t == 0.5) {  // halfway in shape: the middle bone's share of the height
      const double share = U.bones[1].length / H;
      EXPECT_NEAR(share, 0.5 * (1 / 2.6 + 250 / 410.0), 1e-6);
    }
  }
}

/// A bone for rigs built in memory: head, tail, its parent, and a part box of half-width
/// `r` about its whole length, in its own frame (y along the bone).
Bone memoryBone(const char* name, int parent, Vec3 head, Vec3 tail, double r) {
  Bone b;
  b.name = name;
  b.parent = parent;
  b.head = head;
  b.tail = tail;
  b.length = length(tail - head);
  const Vec3 y = normalize(tail - head);
  const Vec3 x = std::abs(y.y) > 0.9 ? Vec3{1, 0, 0} : Vec3{0, -1, 0};
  b.frame = Mat3::fromCols(x, y, cross(x, y));
  b.part.extend({-r, 0, -r});
  b.part.extend({r, b.length, r});
  b.partVertices = 8;
  return b;
}

RigFile memoryRig(const char* name, std::vector<Bone> bones) {
  RigFile rig;
  rig.name = name;
  for (size_t i = 0; i < bones.size(); ++i)
    if (bones[i].parent >= 0) bones[bones[i].parent].children.push_back(static_cast<int>(i));
  rig.skeleton.bones = std::move(bones);
  rig.height = 1;
  rig.bounds.extend({-0.5, 0, -0.5});
  rig.bounds.extend({0.5, 1, 0.5});
  return rig;
}

// A virtual bone whose head lies outside its anchor's box (a spoke beside a thin body
// bone) keeps its offset from the box when the anchor's box widens, instead of being
// magnified with it. Source: a (up, half-width 0.1) with v beside it at x = 0.6; target:
// a alone, half-width 0.4. At t = 0.5 the unified a is 0.25 wide: v's head maps to the
// box face (0.25) plus the 0.5 beyond it, then shrinks halfway toward the box centre:
// x = 0.375 (a linear map would give 0.6 * 2.5 / 2 = 0.75).
TEST(Unify, VirtualJointsPastTheAnchorBoxKeepTheirOffset) {
  RigFile src = memoryRig("s", {memoryBone("a", -1, {0, 0, 0}, {0, 1, 0}, 0.1),
                                memoryBone("v", 0, {0.6, 0.5, 0}, {1.0, 0.5, 0}, 0.1)});
  RigFile dst = memoryRig("d", {memoryBone("a", -1, {0, 0, 0}, {0, 1, 0}, 0.4)});
  Correspondence c;
  c.source = {"s", "s/rig.json", 2};
  c.target = {"d", "d/rig.json", 1};
  c.pairs = {{"one_to_one", {"a"}, {"a"}, -1}, {"one_to_void", {"v"}, {}, -1}};
  for (double t : {0.0, 0.5, 1.0}) {
    UnifiedSkeleton U = buildUnifiedSkeleton(c, src, dst, t, "corr.json");
    ASSERT_EQ(U.bones.size(), 2u);
    const UnifiedBone& v = U.bones[1];
    EXPECT_EQ(v.type, UnifiedType::Virtual);
    const double want = t == 0 ? 0.6 : t == 0.5 ? 0.375 : 0.0;
    EXPECT_NEAR(v.head.x, want, 1e-9) << t;
    EXPECT_NEAR(v.head.y, 0.5, 1e-9) << t;
    EXPECT_NEAR(v.length, 0.4 * (1 - t), 1e-9) << t;
  }
}

// A single bone split against a chain (a hub's body against hips, spine, chest): its void
// spoke hangs from the piece its paired sibling hangs from (the leg, on hips), not from
// the tail piece, where it would ride up with the chest away from the leg.
TEST(Unify, VoidSpokeOfASplitBoneHangsWhereItsSiblingDoes) {
  RigFile src = memoryRig("s", {memoryBone("body", -1, {0, 1, 0}, {0, 1.5, 0}, 0.2),
                                memoryBone("leg", 0, {0.2, 1, 0}, {0.2, 0, 0}, 0.05),
                                memoryBone("spoke", 0, {0, 1.1, -0.3}, {0, 1.1, -0.8}, 0.1)});
  RigFile dst = memoryRig("d", {memoryBone("hips", -1, {0, 1, 0}, {0, 1.2, 0}, 0.2),
                                memoryBone("spine", 0, {0, 1.2, 0}, {0, 1.4, 0}, 0.2),
                                memoryBone("chest", 1, {0, 1.4, 0}, {0, 1.6, 0}, 0.2),
                                memoryBone("thigh", 0, {0.2, 1, 0}, {0.2, 0, 0}, 0.05)});
  Correspondence c;
  c.source = {"s", "s/rig.json", 3};
  c.target = {"d", "d/rig.json", 4};
  c.pairs = {{"one_to_many", {"body"}, {"hips", "spine", "chest"}, -1},
             {"one_to_one", {"leg"}, {"thigh"}, -1},
             {"one_to_void", {"spoke"}, {}, -1}};
  UnifiedSkeleton U = buildUnifiedSkeleton(c, src, dst, 0.5, "corr.json");
  auto parentOf = [&](const std::string& name) -> std::string {
    for (const UnifiedBone& k : U.bones)
      if (k.name == name) return k.parent >= 0 ? U.bones[k.parent].name : "";
    return "?";
  };
  EXPECT_EQ(parentOf("leg"), "hips");
  EXPECT_EQ(parentOf("spoke"), "hips");
  EXPECT_EQ(parentOf("chest"), "spine");
}

// A void bone between paired bones (the horse's Shoulders between its Body and the Neck
// paired with the fox's neck, which hangs from the fox's body) bridges them: at t = 0.5
// it runs from its head, drawn halfway to the body box's centre, to the paired neck's
// head, a lerp of both necks' heads; its box spans that length and is half as thick.
// Shrunk whole, its tail stopped short of the neck and the head came off the body.
TEST(Unify, AVoidBoneBridgesToThePairedBoneItLeadsTo) {
  RigFile src = memoryRig("s", {memoryBone("body", -1, {0, 0, 0}, {0, 1, 0}, 0.2),
                                memoryBone("neck", 0, {0, 1, 0}, {0, 1.5, 0}, 0.05)});
  RigFile dst = memoryRig("d", {memoryBone("body", -1, {0, 0, 0}, {0, 1, 0}, 0.2),
                                memoryBone("shoulders", 0, {0, 1, 0}, {0, 1.5, 0.5}, 0.1),
                                memoryBone("neck", 1, {0, 1.5, 0.5}, {0, 2, 0.5}, 0.05)});
  Correspondence c;
  c.source = {"s", "s/rig.json", 2};
  c.target = {"d", "d/rig.json", 3};
  c.pairs = {{"one_to_one", {"body"}, {"body"}, -1},
             {"one_to_one", {"neck"}, {"neck"}, -1},
             {"one_to_void", {}, {"shoulders"}, -1}};
  UnifiedSkeleton U = buildUnifiedSkeleton(c, src, dst, 0.5, "corr.json");
  const UnifiedBone& shoulders = U.bones[U.find("shoulders")];
  const UnifiedBone& neck = U.bones[U.find("neck")];
  ASSERT_EQ(shoulders.type, UnifiedType::Virtual);
  EXPECT_NEAR(length(neck.head - Vec3{0, 1.25, 0.25}), 0, 1e-9);
  EXPECT_NEAR(length(shoulders.head - Vec3{0, 0.75, 0}), 0, 1e-9);
  EXPECT_NEAR(length(shoulders.tail - neck.head), 0, 1e-9);
  EXPECT_NEAR(shoulders.box.max.y, length(Vec3{0, 0.5, 0.25}), 1e-9);
  EXPECT_NEAR(shoulders.box.max.x, 0.05, 1e-9);
  // On its own side it is the target's bone as it is.
  UnifiedSkeleton T = buildUnifiedSkeleton(c, src, dst, 1, "corr.json");
  const UnifiedBone& own = T.bones[T.find("shoulders")];
  EXPECT_NEAR(length(own.head - Vec3{0, 1, 0}), 0, 1e-9);
  EXPECT_NEAR(length(own.tail - Vec3{0, 1.5, 0.5}), 0, 1e-9);
}

// A part of a few coincident vertices (the fox's thighs: six at the knee) has no box to
// map through: it counts as without geometry and maps through a thin box on its bone,
// while a small real part keeps its own box.
TEST(MappingBox, PointPartsMapThroughTheBoneAxis) {
  Bone b;
  b.length = 2;
  b.partVertices = 6;
  b.part.extend({0.3, 1.9, -0.2});
  EXPECT_FALSE(hasPartGeometry(b, 10.0));
  Box m = mappingBox(b, 10.0);
  EXPECT_NEAR(m.min.y, 0.0, 1e-12);
  EXPECT_NEAR(m.max.y, 2.0, 1e-12);
  EXPECT_NEAR(m.extents().x, 0.01, 1e-12);  // clamped to 1e-3 of the height
  EXPECT_NEAR(m.center().x, 0.0, 1e-12);
  b.part.extend({0.3, 1.9 + 10.0 / 200, -0.2});  // reaches 1/200 of the height
  EXPECT_TRUE(hasPartGeometry(b, 10.0));
  m = mappingBox(b, 10.0);
  EXPECT_NEAR(m.center().x, 0.3, 1e-12);
  EXPECT_NEAR(m.min.y, 0.0, 1e-12);  // reaches back to the joint it hangs from
  EXPECT_NEAR(m.max.y, 1.95, 1e-12);
  b.partVertices = 0;
  EXPECT_FALSE(hasPartGeometry(b, 10.0));
}

// The fox's thighs are such parts (voxelize gives them no grid): the unified thigh follows
// CesiumMan's through the thin box, so it spans the whole bone instead of a speck's share.
TEST(MappingBox, FoxThighsCountAsEmptyAndSpanTheirBone) {
  const testing::SegmentedPair& p = foxToMan();
  RigFile fox = readRigJson(p.sourceRig);
  const Bone& thigh = fox.skeleton.bones[fox.skeleton.find("b_LeftLeg01_015")];
  EXPECT_EQ(thigh.partVertices, 6);
  EXPECT_FALSE(hasPartGeometry(thigh, fox.height));
  UnifiedFile u = unifyAt(p, 0.8);
  for (const UnifiedBone& k : u.skeleton.bones)
    if (k.name == "b_LeftLeg01_015") {
      EXPECT_LT(k.box.min.y, 0.01 * k.length);
      EXPECT_GT(k.box.max.y, 0.99 * k.length);
    }
}

}  // namespace
}  // namespace charmix

namespace charmix {

// At t = 0 every unified bone standing for a whole source bone has that bone's frame, and
// at t = 1 the target's, also where a paired bone hangs from a void bone of one character
// (the llama's Neck below its void Shoulders, the horse's Tail1 below its void Back): its
// roll turns from the one chain's to the other's as the void bone grows. Tracked through
// the void bone only, the Quaternius knight's neck was rolled at t = 0 (0.0002 on a frame
// axis: its bones nearly lie in one plane); from the bone it hung from only, the horse's
// tail at t = 1 (0.033).
TEST(Unify, FramesAtTheEndsAreTheCharacters) {
  const std::pair<const char*, const char*> pairs[] = {
      {"quaternius_knight/KnightCharacter.gltf", "quaternius_llama/Llama.gltf"},
      {"fox/Fox.glb", "quaternius_horse/Horse.gltf"},
      {"fox/Fox.glb", "cesium_man/CesiumMan.glb"}};
  for (auto [a, b] : pairs) {
    std::unique_ptr<testing::SegmentedPair> p = testing::makeSegmentedPair(a, b);
    RigFile src = readRigJson(p->sourceRig), dst = readRigJson(p->targetRig);
    for (double t : {0.0, 1.0}) {
      UnifiedFile u = unifyAt(*p, t);
      int checked = 0;
      for (const UnifiedBone& k : u.skeleton.bones) {
        const BoneRef& r = t == 0 ? k.source : k.target;
        if (k.type == UnifiedType::Virtual || r.empty() || r.from > 0 || r.to < 1) continue;
        const Bone& bone = (t == 0 ? src : dst).skeleton.bones[r.bone];
        for (int c = 0; c < 3; ++c)
          EXPECT_LT(length(k.frame.col(c) - bone.frame.col(c)), 1e-6)
              << a << " -> " << b << " t " << t << " " << k.name << " axis " << c;
        ++checked;
      }
      EXPECT_GT(checked, 5) << a << " -> " << b;
    }
  }
}

}  // namespace charmix
