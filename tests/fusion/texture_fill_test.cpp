// The pieces of texture normalisation on small synthetic images: push-pull filling, the gutter and
// the robust colour fit (fusion/texture_fill.h, fusion/colour_correction.h).
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "facecap/fusion/colour_correction.h"
#include "facecap/fusion/texture_fill.h"
#include "test_support.h"

namespace facecap::fusion {
namespace {

// A horizontal ramp: level 2x + 20 in every channel.
cv::Mat ramp(int size) {
  cv::Mat out(size, size, CV_8UC3);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) out.at<cv::Vec3b>(y, x) = cv::Vec3b::all(static_cast<uchar>(2 * x + 20));
  return out;
}

TEST(FusionTextureFill, HolesTakeTheColoursAroundThemAndKnownTexelsStay) {
  const cv::Mat truth = ramp(64);
  cv::Mat texture = truth.clone();
  cv::Mat holes = cv::Mat::zeros(64, 64, CV_8U);
  cv::rectangle(holes, cv::Rect(20, 20, 12, 12), cv::Scalar(255), cv::FILLED);
  texture.setTo(cv::Scalar(0, 0, 0), holes);
  fill_from_surroundings(&texture, ~holes, holes);
  cv::Mat diff;
  cv::absdiff(texture, truth, diff);
  double worst = 0;
  cv::minMaxLoc(diff.reshape(1), nullptr, &worst);
  // A 12-texel hole in a ramp of 2 levels per texel: push-pull averages symmetric neighbourhoods,
  // so the fill follows the ramp to within a few texels' worth (measured 7 levels).
  EXPECT_LE(worst, 12);
  cv::Mat known_diff;
  diff.copyTo(known_diff, ~holes);
  EXPECT_EQ(cv::countNonZero(known_diff.reshape(1)), 0);
}

TEST(FusionTextureFill, GutterExtendsTheSurfaceByItsWidthOnly) {
  cv::Mat texture = cv::Mat::zeros(64, 64, CV_8UC3);
  cv::Mat surface = cv::Mat::zeros(64, 64, CV_8U);
  cv::circle(surface, cv::Point(32, 32), 10, cv::Scalar(255), cv::FILLED);
  texture.setTo(cv::Scalar(10, 100, 200), surface);
  add_gutter(&texture, surface, 3);
  cv::Mat grown, coloured;
  cv::dilate(surface, grown, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(7, 7)));
  cv::inRange(texture, cv::Scalar(10, 100, 200), cv::Scalar(10, 100, 200), coloured);
  EXPECT_EQ(cv::countNonZero(grown != coloured), 0);
}

TEST(FusionColourCorrection, RobustFitRecoversGainAndOffsetDespiteOutliers) {
  cv::Mat reference(100, 100, CV_8UC3), image(100, 100, CV_8UC3);
  cv::RNG rng(3);
  rng.fill(reference, cv::RNG::UNIFORM, 30, 220);
  const double gain[3] = {1.2, 0.9, 1.05}, offset[3] = {-10, 15, 2};
  image.forEach<cv::Vec3b>([&](cv::Vec3b& p, const int* at) {
    const cv::Vec3b r = reference.at<cv::Vec3b>(at[0], at[1]);
    for (int c = 0; c < 3; ++c) p[c] = cv::saturate_cast<uchar>((r[c] - offset[c]) / gain[c]);
  });
  // A fifth of the texels changed by something other than the light.
  image(cv::Rect(0, 0, 100, 20)).setTo(cv::Scalar(40, 200, 90));
  const cv::Mat mask(100, 100, CV_8U, cv::Scalar(255));
  const ColourCorrection k = fit_colour_correction(image, reference, mask);
  ASSERT_TRUE(k.fitted);
  for (int c = 0; c < 3; ++c) {
    // Rounding of the image (0.5 level) over ~200 levels of range: 1 % and 1.5 levels.
    EXPECT_NEAR(k.gain[c], gain[c], 0.01 * gain[c]) << k.report();
    EXPECT_NEAR(k.offset[c], offset[c], 1.5) << k.report();
    EXPECT_LT(k.rms_after[c], 1.0) << k.report();
  }
  EXPECT_LT(k.samples, 8500);  // the changed fifth was rejected
  cv::Mat corrected = image.clone();
  apply_colour_correction(k, &corrected);
  cv::Mat diff;
  cv::absdiff(corrected(cv::Rect(0, 20, 100, 80)), reference(cv::Rect(0, 20, 100, 80)), diff);
  double worst = 0;
  cv::minMaxLoc(diff.reshape(1), nullptr, &worst);
  EXPECT_LE(worst, 2);
}

TEST(FusionColourCorrection, TooFewTexelsGiveTheIdentity) {
  const cv::Mat a(8, 8, CV_8UC3, cv::Scalar(100, 100, 100));  // 64 texels, under min_samples
  const ColourCorrection k = fit_colour_correction(a, a, cv::Mat(8, 8, CV_8U, cv::Scalar(255)));
  EXPECT_FALSE(k.fitted);
  EXPECT_EQ(k.gain[0], 1.0);
  ColourFitOptions bad;
  bad.clip_low = 200;
  bad.clip_high = 100;
  EXPECT_EQ(test::thrown_kind([&] { fit_colour_correction(a, a, cv::Mat(8, 8, CV_8U, cv::Scalar(255)), bad); }), ErrorKind::usage);
}

}  // namespace
}  // namespace facecap::fusion
