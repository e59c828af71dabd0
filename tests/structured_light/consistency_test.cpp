// The spatial-consistency pass after decoding (consistency.h) on synthetic decoded maps.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "facecap/structured_light/consistency.h"

namespace sl = facecap::structured_light;

namespace {

// A decoded surface seen obliquely: columns climb `slope` projector px per camera px, rows 0.8.
sl::Decoded ramp(int w, int h, float slope) {
  sl::Decoded d;
  d.column.create(h, w, CV_32FC1);
  d.row.create(h, w, CV_32FC1);
  d.mask = cv::Mat(h, w, CV_8UC1, cv::Scalar(255));
  d.confidence = cv::Mat(h, w, CV_32FC1, cv::Scalar(0.5));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      d.column.at<float>(y, x) = 100 + slope * x + 0.3f * y;
      d.row.at<float>(y, x) = 50 + 0.8f * y;
    }
  return d;
}

}  // namespace

// A steep but continuous surface (5 projector px per camera px, under half a 16-px period) loses
// nothing.
TEST(Consistency, SteepSmoothSurfaceKeepsEveryPixel) {
  sl::Decoded d = ramp(40, 30, 5.0f);
  EXPECT_EQ(sl::reject_neighbour_jumps(d, 8, 8), 0);
  EXPECT_EQ(cv::countNonZero(d.mask), 40 * 30);
}

// A pixel one period off (a wrongly picked period) is rejected, and so are its 8 neighbours
// (either side of a jump may be the wrong one); pixels two away are kept, and every rejected pixel
// is NaN in both maps with confidence 0.
TEST(Consistency, APixelAPeriodOffIsRejectedWithItsNeighboursOnly) {
  sl::Decoded d = ramp(40, 30, 1.2f);
  d.column.at<float>(10, 20) += 16;
  EXPECT_EQ(sl::reject_neighbour_jumps(d, 8, 8), 9);
  for (int y = 8; y <= 12; ++y)
    for (int x = 18; x <= 22; ++x) {
      const bool near = std::abs(y - 10) <= 1 && std::abs(x - 20) <= 1;
      EXPECT_EQ(d.mask.at<uchar>(y, x), near ? 0 : 255) << x << "," << y;
      EXPECT_EQ(std::isnan(d.column.at<float>(y, x)), near);
      EXPECT_EQ(std::isnan(d.row.at<float>(y, x)), near);
      EXPECT_EQ(d.confidence.at<float>(y, x) == 0.0f, near);
    }
}

// Rows are checked with their own limit; 0 turns a direction off; undecoded (NaN) neighbours never
// reject anything.
TEST(Consistency, LimitsPerDirectionAndUndecodedNeighbours) {
  sl::Decoded d = ramp(20, 20, 1.0f);
  d.row.at<float>(5, 5) += 16;
  sl::Decoded off = d;
  off.column = d.column.clone();
  off.row = d.row.clone();
  off.mask = d.mask.clone();
  off.confidence = d.confidence.clone();
  EXPECT_EQ(sl::reject_neighbour_jumps(off, 8, 0), 0);
  EXPECT_EQ(sl::reject_neighbour_jumps(d, 8, 8), 9);

  sl::Decoded holes = ramp(20, 20, 1.0f);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int x = 0; x < 20; ++x) {
    holes.column.at<float>(7, x) = nan;
    holes.row.at<float>(7, x) = nan;
    holes.mask.at<uchar>(7, x) = 0;
  }
  EXPECT_EQ(sl::reject_neighbour_jumps(holes, 8, 8), 0);
  EXPECT_EQ(cv::countNonZero(holes.mask), 19 * 20);
}
