// charmix-correspond end to end on segmented real characters: the file format, the
// image, refusals with exit code 2 and no partial output, and no overwriting.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/errors.h"
#include "io/correspondence_edits.h"
#include "io/correspondence_json.h"
#include "io/rig_json.h"
#include "testkit/temp_dir.h"

namespace charmix::testing {
namespace {

const std::string kBin = CHARMIX_BIN_DIR;
const std::string kData = CHARMIX_TEST_DATA;

class CorrespondCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    for (auto [name, file] :
         {std::pair{"horse", "quaternius_horse/Horse.gltf"},
          std::pair{"llama", "quaternius_llama/Llama.gltf"}, std::pair{"fox", "fox/Fox.glb"}}) {
      std::string err;
      int rc = runCommand(kBin + "/charmix-segment " + kData + "/characters/" + file + " -o " +
                              dir_->file(name) + " --no-preview --quiet",
                          nullptr, &err);
      ASSERT_EQ(rc, 0) << err;
    }
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::string run(const std::string& args, int* rc) {
    std::string out, err;
    *rc = runCommand(kBin + "/charmix-correspond " + args, &out, &err);
    return err;
  }
  static TempDir* dir_;
};
TempDir* CorrespondCli::dir_ = nullptr;

TEST_F(CorrespondCli, WritesEveryBoneOnceInTheDesignFormatAndAnImage) {
  std::string out = dir_->file("fox_horse.json"), png = dir_->file("fox_horse.png");
  int rc;
  std::string err = run(dir_->file("fox/rig.json") + " " + dir_->file("horse/rig.json") + " -o " +
                            out + " --image " + png + " --image-size 128 --quiet",
                        &rc);
  ASSERT_EQ(rc, 0) << err;
  Correspondence c = readCorrespondenceJson(out);
  EXPECT_EQ(c.source.bones, 24);
  EXPECT_EQ(c.target.bones, 28);
  RigFile fox = readRigJson(dir_->file("fox/rig.json"));
  RigFile horse = readRigJson(dir_->file("horse/rig.json"));
  EXPECT_NO_THROW(checkCovers(c, fox.skeleton, horse.skeleton, out));
  std::string text = readText(out);
  EXPECT_NE(text.find("\"format\": \"charmix.correspondence/1\""), std::string::npos);
  EXPECT_GT(std::filesystem::file_size(png), 1000u);
}

TEST_F(CorrespondCli, BadEditIsRefusedWithExitTwoAndNoOutput) {
  std::string edits = dir_->file("edits.json"), out = dir_->file("refused.json");
  writeText(edits, R"({"format": "charmix.correspondence-edits/1",
                       "pairs": [{"source": "b_Wing_99", "target": "Head"}]})");
  int rc;
  std::string err = run(dir_->file("fox/rig.json") + " " + dir_->file("horse/rig.json") + " -o " +
                            out + " --edit " + edits + " --image " + dir_->file("refused.png"),
                        &rc);
  EXPECT_EQ(rc, 2);
  EXPECT_NE(err.find("edits.json"), std::string::npos) << err;
  EXPECT_NE(err.find("b_Wing_99"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(dir_->file("refused.png")));
}

TEST_F(CorrespondCli, EditForcesThePairInTheOutput) {
  std::string edits = dir_->file("swap.json"), out = dir_->file("edited.json");
  writeText(edits, R"({"format": "charmix.correspondence-edits/1",
                       "pairs": [{"source": "b_Tail01_012", "target": null},
                                 {"source": "b_Head_05", "target": "Head"}]})");
  int rc;
  std::string err = run(dir_->file("fox/rig.json") + " " + dir_->file("horse/rig.json") + " -o " +
                            out + " --edit " + edits + " --quiet",
                        &rc);
  ASSERT_EQ(rc, 0) << err;
  Correspondence c = readCorrespondenceJson(out);
  bool headPair = false, tailVoid = false;
  for (const CorrespondencePair& p : c.pairs) {
    if (p.source == std::vector<std::string>{"b_Head_05"}) headPair = p.target == std::vector<std::string>{"Head"};
    if (p.source == std::vector<std::string>{"b_Tail01_012"}) tailVoid = p.kind == "one_to_void";
  }
  EXPECT_TRUE(headPair);
  EXPECT_TRUE(tailVoid);
}

TEST_F(CorrespondCli, DoesNotOverwriteAFileItDidNotWrite) {
  std::string out = dir_->file("mine.json");
  writeText(out, "{\"my\": \"notes\"}\n");
  int rc;
  std::string err =
      run(dir_->file("fox/rig.json") + " " + dir_->file("horse/rig.json") + " -o " + out, &rc);
  EXPECT_NE(rc, 0);
  EXPECT_EQ(readText(out), "{\"my\": \"notes\"}\n");
  run(dir_->file("fox/rig.json") + " " + dir_->file("horse/rig.json") + " -o " + out + " --force --quiet", &rc);
  EXPECT_EQ(rc, 0);
  EXPECT_NO_THROW(readCorrespondenceJson(out));
}

/// How many of the fox's upper arms pair one-to-one with the Quaternius forelegs in `file`.
int forelegPairs(const std::string& file) {
  int n = 0;
  for (const CorrespondencePair& p : readCorrespondenceJson(file).pairs)
    n += (p.source == std::vector<std::string>{"b_LeftUpperArm_09"} &&
          p.target == std::vector<std::string>{"FrontLeg.L"}) ||
         (p.source == std::vector<std::string>{"b_RightUpperArm_06"} &&
          p.target == std::vector<std::string>{"FrontLeg.R"});
  return n;
}

TEST_F(CorrespondCli, WarnsOfLimbsBothLoseAndItsSuggestedEditsPairThem) {
  // The fox's forelegs hang from its spine, the llama's from its body: without repairs
  // or body parts both pairs go to void.
  const std::string rigs = dir_->file("fox/rig.json") + " " + dir_->file("llama/rig.json");
  std::string out = dir_->file("lost.json"), edits = dir_->file("suggested.json");
  int rc;
  std::string err =
      run(rigs + " -o " + out + " --no-repair --body-parts 0 --suggest-edits " + edits, &rc);
  ASSERT_EQ(rc, 0) << err;
  EXPECT_NE(err.find("warning: 2 limbs void on both characters"), std::string::npos) << err;
  EXPECT_NE(err.find("b_LeftUpperArm_09 (source) / FrontLeg.L (target)"), std::string::npos) << err;
  CorrespondenceEdits e = readCorrespondenceEdits(edits);
  ASSERT_EQ(e.pairs.size(), 2u);
  // Re-solved with them, the forelegs pair and nothing is lost.
  std::string fixed = dir_->file("kept.json");
  err = run(rigs + " -o " + fixed + " --no-repair --body-parts 0 --edit " + edits +
            " --suggest-edits " +
                dir_->file("none.json"),
            &rc);
  ASSERT_EQ(rc, 0) << err;
  EXPECT_EQ(err.find("warning"), std::string::npos) << err;
  EXPECT_TRUE(readCorrespondenceEdits(dir_->file("none.json")).pairs.empty());
  EXPECT_EQ(forelegPairs(fixed), 2);
  // The repairs, on by default, do the same unasked (--repair says so explicitly).
  for (const char* flags : {"", " --repair"}) {
    std::string repaired = dir_->file("repaired.json");
    err = run(rigs + " -o " + repaired + " --force" + flags, &rc);
    ASSERT_EQ(rc, 0) << err;
    EXPECT_EQ(err.find("warning"), std::string::npos) << err;
    EXPECT_EQ(forelegPairs(repaired), 2) << flags;
  }
  err = run(rigs + " -o " + dir_->file("both.json") + " --repair --no-repair", &rc);
  EXPECT_NE(rc, 0);
  EXPECT_NE(err.find("--repair and --no-repair"), std::string::npos) << err;
  EXPECT_FALSE(std::filesystem::exists(dir_->file("both.json")));
  // The suggestions file is not replaced unasked, and then nothing is written.
  const std::string before = readText(edits);
  std::string again = dir_->file("again.json");
  err = run(rigs + " -o " + again + " --suggest-edits " + edits, &rc);
  EXPECT_NE(rc, 0);
  EXPECT_NE(err.find("suggested.json"), std::string::npos) << err;
  EXPECT_EQ(readText(edits), before);
  EXPECT_FALSE(std::filesystem::exists(again));
}

TEST(CorrespondenceJson, RoundTripsAndRejectsAKindThatContradictsItsSides) {
  TempDir dir;
  Correspondence c;
  c.source = {"a", "a/rig.json", 3};
  c.target = {"b", "b/rig.json", 2};
  c.pairs = {{"one_to_one", {"x"}, {"p"}, 0.5},
             {"one_to_many", {"y", "z"}, {"q"}, -1}};
  writeCorrespondenceJson(dir.file("c.json"), c);
  Correspondence r = readCorrespondenceJson(dir.file("c.json"));
  ASSERT_EQ(r.pairs.size(), 2u);
  EXPECT_EQ(r.pairs[1].source, (std::vector<std::string>{"y", "z"}));
  EXPECT_DOUBLE_EQ(r.pairs[0].cost, 0.5);
  EXPECT_LT(r.pairs[1].cost, 0);
  std::string text = readText(dir.file("c.json"));
  text.replace(text.find("one_to_many"), 11, "one_to_void");
  writeText(dir.file("bad.json"), text);
  try {
    readCorrespondenceJson(dir.file("bad.json"));
    FAIL() << "accepted a wrong kind";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("pairs[1].kind"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace charmix::testing
