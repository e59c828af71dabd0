// The scanner profile (scanner.h): its tuned defaults, the live sequence it chooses for a projector,
// and the checks of its options.
#include <gtest/gtest.h>

#include "facecap/core/error.h"
#include "facecap/structured_light/scanner.h"

namespace facecap::structured_light {
namespace {

TEST(ScannerProfile, DefaultsAreTheTunedOnes) {
  const ScannerProfile p;
  EXPECT_EQ(p.phase_steps, 8);
  EXPECT_EQ(p.phase_period, 16);
  EXPECT_TRUE(p.phase_rows);
  EXPECT_DOUBLE_EQ(p.triangulation.min_support_fraction, 0.5);
  EXPECT_DOUBLE_EQ(p.max_fringe_span_periods, 0.25);
  std::string why;
  EXPECT_TRUE(p.IsValid(&why)) << why;
}

TEST(ScannerProfile, RowsGetPhaseWhereThePeriodDividesTheHeight) {
  const ScannerProfile p;
  const PatternSequence both = p.sequence_for(1024, 768);
  EXPECT_EQ(both.phase_column_steps(), 8);
  EXPECT_EQ(both.phase_column_period(), 16);
  EXPECT_EQ(both.phase_row_steps(), 8);
  EXPECT_GT(both.row_bits(), 0);
  // The DLPC350's 912x1140: 16 does not divide 1140, so rows keep Gray code only.
  ScannerProfile dlp = p;
  const PatternSequence columns = dlp.sequence_for(912, 1140);
  EXPECT_EQ(columns.phase_column_steps(), 8);
  EXPECT_EQ(columns.phase_row_steps(), 0);
  EXPECT_GT(columns.row_bits(), 0);
  dlp.phase_steps = 0;
  const PatternSequence gray = dlp.sequence_for(1024, 768);
  EXPECT_EQ(gray.phase_column_steps(), 0);
  EXPECT_EQ(gray.phase_row_steps(), 0);
}

TEST(ScannerProfile, BadOptionsAreNamed) {
  ScannerProfile p;
  p.decode.min_white_black = -1;
  std::string why;
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_NE(why.find("decoding"), std::string::npos) << why;
  p = ScannerProfile{};
  p.triangulation.min_support_fraction = 2;
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_NE(why.find("triangulation"), std::string::npos) << why;
  p = ScannerProfile{};
  p.max_fringe_span_periods = -0.5;
  EXPECT_FALSE(p.IsValid(&why));
  p = ScannerProfile{};
  p.phase_period = 15;  // does not divide 1024
  try {
    p.sequence_for(1024, 768);
    FAIL() << "a period that does not divide the width was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::usage);
  }
}

}  // namespace
}  // namespace facecap::structured_light
