// charmix-segment on hostile files: exit code 2, one line naming the file and the
// problem, and no rig.json left behind.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <algorithm>
#include <cstring>

#include "core/base_colour.h"
#include "io/character_reader.h"
#include "io/ply.h"
#include "testkit/procedural_gltf.h"
#include "testkit/temp_dir.h"

namespace charmix {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

const std::string kSegment = std::string(CHARMIX_BIN_DIR) + "/charmix-segment";
const std::string kChars = std::string(CHARMIX_TEST_DATA) + "/characters";

struct Outcome {
  int code;
  std::string out, err;
  bool rigWritten;
};

Outcome segment(const std::string& input, const TempDir& dir, const std::string& flags = "") {
  Outcome o;
  std::string outDir = dir.file("out");
  o.code = testing::runCommand(kSegment + " '" + input + "' -o '" + outDir + "' " + flags, &o.out,
                               &o.err);
  o.rigWritten = fs::exists(outDir + "/rig.json");
  return o;
}

void expectCleanRejection(const Outcome& o, const std::string& file, const std::string& problem) {
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_FALSE(o.rigWritten);
  // One line, naming the file and the problem.
  ASSERT_FALSE(o.err.empty());
  EXPECT_EQ(o.err.find('\n'), o.err.size() - 1) << o.err;
  EXPECT_NE(o.err.find(file), std::string::npos) << o.err;
  EXPECT_NE(o.err.find(problem), std::string::npos) << o.err;
}

nlohmann::json readJson(const std::string& path) {
  return nlohmann::json::parse(testing::readText(path));
}

TEST(SegmentBadInput, EmptyFile) {
  TempDir d;
  testing::writeText(d.file("empty.glb"), "");
  expectCleanRejection(segment(d.file("empty.glb"), d), d.file("empty.glb"), "empty");
}

TEST(SegmentBadInput, TruncatedGlb) {
  TempDir d;
  std::string fox = testing::readText(kChars + "/fox/Fox.glb");
  testing::writeText(d.file("half.glb"), fox.substr(0, fox.size() / 2));
  expectCleanRejection(segment(d.file("half.glb"), d), d.file("half.glb"), "invalid .glb");
}

TEST(SegmentBadInput, RandomBytes) {
  TempDir d;
  std::mt19937 rng(7);
  std::string junk(4096, '\0');
  for (char& c : junk) c = static_cast<char>(rng());
  testing::writeText(d.file("junk.gltf"), junk);
  expectCleanRejection(segment(d.file("junk.gltf"), d), d.file("junk.gltf"), "invalid glTF");
}

TEST(SegmentBadInput, NoSkin) {
  TempDir d;
  testing::writeText(d.file("plain.gltf"),
                     R"({"asset":{"version":"2.0"},"nodes":[{"name":"a"}],"scenes":[{"nodes":[0]}]})");
  expectCleanRejection(segment(d.file("plain.gltf"), d), d.file("plain.gltf"), "skins: no skin");
}

TEST(SegmentBadInput, AccessorPastItsBuffer) {
  TempDir d;
  fs::copy_file(kChars + "/quaternius_cow/Cow.bin", d.file("Cow.bin"));
  nlohmann::json j = readJson(kChars + "/quaternius_cow/Cow.gltf");
  // The first primitive's POSITION accessor claims far more vertices than exist.
  int acc = j["meshes"][0]["primitives"][0]["attributes"]["POSITION"];
  j["accessors"][acc]["count"] = 1000000;
  testing::writeText(d.file("Cow.gltf"), j.dump());
  Outcome o = segment(d.file("Cow.gltf"), d);
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_FALSE(o.rigWritten);
  EXPECT_NE(o.err.find(d.file("Cow.gltf")), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("accessor"), std::string::npos) << o.err;
}

TEST(SegmentBadInput, NanPositions) {
  TempDir d;
  testing::writeProceduralGltf(testing::threeJointChain(), d.file("nan.gltf"), false);
  nlohmann::json j = readJson(d.file("nan.gltf"));
  int acc = j["meshes"][0]["primitives"][0]["attributes"]["POSITION"];
  size_t off = j["bufferViews"][int(j["accessors"][acc]["bufferView"])].value("byteOffset", 0);
  std::string bin = testing::readText(d.file("buffer.bin"));
  float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&bin[off + 4], &nan, 4);
  testing::writeText(d.file("buffer.bin"), bin);
  expectCleanRejection(segment(d.file("nan.gltf"), d), d.file("nan.gltf"), "non-finite");
}

TEST(SegmentBadInput, JointCycle) {
  TempDir d;
  testing::writeProceduralGltf(testing::threeJointChain(), d.file("cycle.gltf"));
  nlohmann::json j = readJson(d.file("cycle.gltf"));
  // Node 0 is the armature, 1..3 the joints: detach j0 and hang it under j2.
  auto& rootKids = j["nodes"][0]["children"];
  rootKids.erase(std::remove(rootKids.begin(), rootKids.end(), 1), rootKids.end());
  j["nodes"][3]["children"] = {1};
  testing::writeText(d.file("cycle.gltf"), j.dump());
  expectCleanRejection(segment(d.file("cycle.gltf"), d), d.file("cycle.gltf"), "cycle");
}

TEST(SegmentBadInput, MissingSideBuffer) {
  TempDir d;
  fs::copy_file(kChars + "/quaternius_cow/Cow.gltf", d.file("Cow.gltf"));
  Outcome o = segment(d.file("Cow.gltf"), d);
  expectCleanRejection(o, d.file("Cow.gltf"), "Cow.bin");
}

TEST(SegmentBadInput, MissingFileAndUnknownExtension) {
  TempDir d;
  expectCleanRejection(segment(d.file("nope.glb"), d), d.file("nope.glb"), "cannot open");
  testing::writeText(d.file("x.fbx"), "binary");
  Outcome o = segment(d.file("x.fbx"), d);
  EXPECT_EQ(o.code, 3);
  EXPECT_FALSE(o.rigWritten);
}

TEST(SegmentBadInput, BadFlags) {
  TempDir d;
  Outcome o = segment(kChars + "/fox/Fox.glb", d, "--preview-size 3");
  EXPECT_EQ(o.code, 2);
  EXPECT_FALSE(o.rigWritten);
  EXPECT_NE(o.err.find("--preview-size"), std::string::npos);
}

TEST(SegmentOutput, RefusesToReplaceUserFilesWithoutForce) {
  TempDir d;
  fs::create_directories(d.file("out"));
  testing::writeText(d.file("out/rig.json"), "{\"mine\": true}");
  Outcome o = segment(kChars + "/fox/Fox.glb", d);
  EXPECT_EQ(o.code, 4);
  EXPECT_EQ(testing::readText(d.file("out/rig.json")), "{\"mine\": true}");
  EXPECT_FALSE(fs::exists(d.file("out/rest.ply")));
  Outcome forced = segment(kChars + "/fox/Fox.glb", d, "--force");
  EXPECT_EQ(forced.code, 0) << forced.err;
  // Its own earlier output is replaced without asking (build graphs re-run stages).
  Outcome again = segment(kChars + "/fox/Fox.glb", d);
  EXPECT_EQ(again.code, 0) << again.err;
  for (const auto& f : fs::directory_iterator(d.file("out")))
    EXPECT_EQ(f.path().string().find(".tmp"), std::string::npos) << "temporary left behind";
}

// A character whose texture is missing is still a character: exit 0, its factor colour
// (times its vertex colours) in rest.ply, and one warning line naming the image.
TEST(SegmentBadInput, MissingTextureImageLeavesTheFactorColourWithAWarning) {
  TempDir d;
  nlohmann::json cat = nlohmann::json::parse(testing::readText(kChars + "/quaternius_cube_cat/Cat.gltf"));
  cat["images"] = {{{"name", "CatAtlas"}, {"uri", "Cat_atlas_missing.png"}}};
  testing::writeText(d.file("Cat.gltf"), cat.dump());
  Outcome o = segment(d.file("Cat.gltf"), d, "--no-preview");
  EXPECT_EQ(o.code, 0) << o.err;
  ASSERT_TRUE(o.rigWritten);
  EXPECT_EQ(o.err.find('\n'), o.err.size() - 1) << o.err;
  EXPECT_NE(o.err.find("warning"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("CatAtlas"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("factor colour"), std::string::npos) << o.err;
  const Character ch = loadCharacter(d.file("Cat.gltf"), true);
  const PlyMesh rest = readPly(d.file("out/rest.ply"));
  ASSERT_EQ(rest.colors.size(), ch.mesh.vertexColours.size());
  for (size_t v = 0; v < rest.colors.size(); ++v) {
    // No factor in the file: white, so the vertex colour alone.
    ASSERT_EQ(rest.colors[v], linearToSrgb8(ch.mesh.vertexColours[v])) << v;
  }
}

}  // namespace
}  // namespace charmix
