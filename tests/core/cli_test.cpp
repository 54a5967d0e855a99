#include <gtest/gtest.h>

#include "core/cli.h"
#include "core/errors.h"

namespace charmix {
namespace {

CommandLine makeCli() {
  return CommandLine("tool", "does things", {"IN"},
                     {{"output", "DIR", "", "output"},
                      {"resolution", "N", "128", "voxels"},
                      {"force", "", "", "replace"}});
}

TEST(CommandLine, AcceptsSpaceAndEqualsForms) {
  CommandLine cli = makeCli();
  const char* argv[] = {"tool", "in.glb", "--resolution=64", "-o", "out", "--force"};
  ASSERT_TRUE(cli.parse(6, argv));
  EXPECT_EQ(cli.integer("resolution", 32, 512), 64);
  EXPECT_EQ(cli.value("output"), "out");
  EXPECT_TRUE(cli.flag("force"));
  EXPECT_EQ(cli.positional().at(0), "in.glb");
}

TEST(CommandLine, DefaultsApplyWhenNotGiven) {
  CommandLine cli = makeCli();
  const char* argv[] = {"tool", "in.glb", "--resolution", "256"};
  ASSERT_TRUE(cli.parse(4, argv));
  EXPECT_EQ(cli.integer("resolution", 32, 512), 256);
  EXPECT_FALSE(cli.flag("force"));
}

TEST(CommandLine, RejectsUnknownRepeatedAndOutOfRange) {
  {
    CommandLine cli = makeCli();
    const char* argv[] = {"tool", "in", "--resolutoin=3"};
    EXPECT_THROW(cli.parse(3, argv), ConfigError);
  }
  {
    CommandLine cli = makeCli();
    const char* argv[] = {"tool", "in", "--force", "--force"};
    EXPECT_THROW(cli.parse(4, argv), ConfigError);
  }
  {
    CommandLine cli = makeCli();
    const char* argv[] = {"tool", "in", "--resolution", "9000"};
    ASSERT_TRUE(cli.parse(4, argv));
    EXPECT_THROW(cli.integer("resolution", 32, 512), ConfigError);
  }
  {
    CommandLine cli = makeCli();
    const char* argv[] = {"tool"};
    EXPECT_THROW(cli.parse(1, argv), ConfigError);
  }
}

TEST(CommandLine, UsageListsEveryOptionWithDefault) {
  std::string u = makeCli().usage();
  EXPECT_NE(u.find("--resolution N"), std::string::npos);
  EXPECT_NE(u.find("(default: 128)"), std::string::npos);
  EXPECT_NE(u.find("--force"), std::string::npos);
  EXPECT_NE(u.find("--help"), std::string::npos);
}

TEST(CommandLine, UsageStartsEveryHelpTextInOneColumn) {
  CommandLine cli("tool", "does things", {"IN"},
                  {{"force", "", "", "replace"},
                   {"a-rather-long-option-name", "EDITS.json", "", "the long one"}});
  const std::string u = cli.usage();
  const size_t shortLine = u.rfind('\n', u.find("replace")) + 1;
  const size_t longLine = u.rfind('\n', u.find("the long one")) + 1;
  EXPECT_EQ(u.find("replace") - shortLine, u.find("the long one") - longLine) << u;
  // and at least two spaces after the longest option
  EXPECT_NE(u.find("--a-rather-long-option-name EDITS.json  the long one"), std::string::npos) << u;
}

TEST(GuardedMain, MapsErrorsToExitCodes) {
  EXPECT_EQ(guardedMain("t", [] { return 0; }), 0);
  EXPECT_EQ(guardedMain("t", []() -> int { throw InputError("f", "x", "bad"); }), 2);
  EXPECT_EQ(guardedMain("t", []() -> int { throw UnsupportedError("f", "x", "no"); }), 3);
  EXPECT_EQ(guardedMain("t", []() -> int { throw IoError("f", "full"); }), 4);
  EXPECT_EQ(guardedMain("t", []() -> int { throw ConfigError("flag"); }), 2);
}

}  // namespace
}  // namespace charmix
