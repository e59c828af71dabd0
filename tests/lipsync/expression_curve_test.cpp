// Expression curves mixed into the speech weights (expression_curve.h).
#include <gtest/gtest.h>

#include "facecap/core/error.h"
#include "facecap/lipsync/expression_curve.h"
#include "test_support.h"

namespace facecap::lipsync {
namespace {

std::string usage_error(const std::string& text) {
  try {
    parse_expression_curve(text, "--expression");
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::usage) << e.what();
    EXPECT_EQ(e.subject(), "--expression");
    return e.problem();
  }
  ADD_FAILURE() << "'" << text << "' was accepted";
  return "";
}

TEST(ExpressionCurve, ParsesAndInterpolatesPiecewiseLinearly) {
  const ExpressionCurve c = parse_expression_curve(" cheek_raise = 0:0, 0.5:0.6 ,3:0.6,3.5:0", "--expression");
  EXPECT_EQ(c.target, "cheek_raise");
  ASSERT_EQ(c.points.size(), 4u);
  EXPECT_DOUBLE_EQ(c.at(0.25), 0.3);
  EXPECT_DOUBLE_EQ(c.at(2.0), 0.6);
  EXPECT_NEAR(c.at(3.25), 0.3, 1e-12);
  EXPECT_DOUBLE_EQ(c.at(-1), 0.0);
  EXPECT_DOUBLE_EQ(c.at(10), 0.0);
  const ExpressionCurve held = parse_expression_curve("mouth_stretch=0:0.4", "--expression");
  EXPECT_DOUBLE_EQ(held.at(0), 0.4);
  EXPECT_DOUBLE_EQ(held.at(99), 0.4);
}

TEST(ExpressionCurve, MalformedCurvesNameTheFlag) {
  EXPECT_NE(usage_error("cheek_raise").find("NAME=TIME:WEIGHT"), std::string::npos);
  EXPECT_NE(usage_error("=0:1").find("names no target"), std::string::npos);
  EXPECT_NE(usage_error("smile=").find("empty point"), std::string::npos);
  EXPECT_NE(usage_error("smile=0:0,,1:1").find("empty point"), std::string::npos);
  EXPECT_NE(usage_error("smile=0.5").find("'0.5' is not TIME:WEIGHT"), std::string::npos);
  EXPECT_NE(usage_error("smile=0:x").find("two numbers"), std::string::npos);
  EXPECT_NE(usage_error("smile=0:nan").find("two numbers"), std::string::npos);
  EXPECT_NE(usage_error("smile=-1:0").find("negative time"), std::string::npos);
  EXPECT_NE(usage_error("smile=0:1.5").find("outside [0, 1]"), std::string::npos);
  EXPECT_NE(usage_error("smile=1:0,1:1").find("must increase"), std::string::npos);
}

TEST(ExpressionCurve, MixesIntoItsTargetAndRefusesATargetTheModelLacks) {
  WeightTrack w;
  w.fps = 10;
  w.targets = {"viseme_aa", "eyes_close"};
  w.frames = {{0.5f, 0.0f}, {0.5f, 0.0f}, {0.5f, 0.0f}, {0.5f, 0.8f}};
  w.duration_s = 0.4;
  mix_expression(w, parse_expression_curve("eyes_close=0.1:0,0.2:1,0.3:0", "--expression"));
  EXPECT_FLOAT_EQ(w.frames[0][1], 0.0f);
  EXPECT_FLOAT_EQ(w.frames[2][1], 1.0f);
  EXPECT_FLOAT_EQ(w.frames[3][1], 0.8f);
  mix_expression(w, parse_expression_curve("viseme_aa=0:0.7", "--expression"));
  EXPECT_FLOAT_EQ(w.frames[1][0], 1.0f);  // 0.5 + 0.7, held at one
  try {
    mix_expression(w, parse_expression_curve("smile=0:1", "--expression"));
    FAIL() << "a target the model lacks was mixed";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::inconsistent);
    EXPECT_NE(std::string(e.what()).find("smile"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("viseme_aa, eyes_close"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace facecap::lipsync
