#include "shot/t_curve.h"

#include <gtest/gtest.h>

#include "core/errors.h"

namespace charmix {
namespace {

TEST(TCurve, ConstantIsTheSameAtEveryFrame) {
  TCurve c = TCurve::constant(0.25);
  EXPECT_EQ(c.at(-5), 0.25);
  EXPECT_EQ(c.at(0), 0.25);
  EXPECT_EQ(c.at(1000), 0.25);
}

TEST(TCurve, LinearHitsKeysAndInterpolatesBetween) {
  TCurve c = TCurve::keyed({{0, 0.0, TInterp::Linear}, {4, 1.0, TInterp::Linear}});
  EXPECT_DOUBLE_EQ(c.at(0), 0.0);
  EXPECT_DOUBLE_EQ(c.at(1), 0.25);
  EXPECT_DOUBLE_EQ(c.at(2), 0.5);
  EXPECT_DOUBLE_EQ(c.at(3), 0.75);
  EXPECT_DOUBLE_EQ(c.at(4), 1.0);
}

TEST(TCurve, ClampsToTheEndKeysOutsideTheirRange) {
  TCurve c = TCurve::keyed({{10, 0.2, TInterp::Linear}, {20, 0.6, TInterp::Linear}});
  EXPECT_DOUBLE_EQ(c.at(0), 0.2);
  EXPECT_DOUBLE_EQ(c.at(25), 0.6);
}

TEST(TCurve, SmoothstepEasesInAndOut) {
  TCurve c = TCurve::keyed({{0, 0.0, TInterp::Smoothstep}, {4, 1.0, TInterp::Linear}});
  // s(u) = 3u^2 - 2u^3: s(1/4) = 5/32, s(1/2) = 1/2, s(3/4) = 27/32
  EXPECT_DOUBLE_EQ(c.at(1), 5.0 / 32.0);
  EXPECT_DOUBLE_EQ(c.at(2), 0.5);
  EXPECT_DOUBLE_EQ(c.at(3), 27.0 / 32.0);
  EXPECT_DOUBLE_EQ(c.at(4), 1.0);
}

TEST(TCurve, HoldKeepsTheKeyValueUntilTheNextKey) {
  TCurve c = TCurve::keyed({{0, 0.0, TInterp::Hold}, {3, 0.5, TInterp::Linear}, {5, 1.0, TInterp::Linear}});
  EXPECT_EQ(c.at(0), 0.0);
  EXPECT_EQ(c.at(2), 0.0);
  EXPECT_EQ(c.at(3), 0.5);
  EXPECT_DOUBLE_EQ(c.at(4), 0.75);
}

TEST(TCurve, RejectsKeysThatDoNotIncrease) {
  EXPECT_THROW(TCurve::keyed({{2, 0.0, TInterp::Linear}, {2, 1.0, TInterp::Linear}}), ConfigError);
  EXPECT_THROW(TCurve::keyed({}), ConfigError);
}

TEST(TCurve, FormatsTForStableCommandLines) {
  EXPECT_EQ(formatT(0), "0");
  EXPECT_EQ(formatT(1), "1");
  EXPECT_EQ(formatT(0.5), "0.5");
  EXPECT_EQ(formatT(1.0 / 3.0), "0.333333");
  EXPECT_EQ(formatT(0.1 + 0.2), formatT(0.3));  // rounding noise gives the same command
}

}  // namespace
}  // namespace charmix
