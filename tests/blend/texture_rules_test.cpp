// The texture rules against their formulas (blend/texture.h), recomputed here independently in double
// precision pixel by pixel (no shared code with the SIMD kernel), on small hand-made textures
// (truth_model_test.cpp compares them on the ground-truth model's faces). Tolerance: 1 level per
// channel, the rounding of the 8-bit result plus float accumulation (the bound of docs/accuracy.md).
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>

#include "facecap/blend/texture.h"
#include "facecap/core/error.h"
#include "blend_checks.h"

namespace facecap::blend {
namespace {

// Textures of an odd width so that the vector loop's scalar tail runs too.
std::vector<cv::Mat> random_textures(int count, cv::Size size, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> level(0, 255);
  std::vector<cv::Mat> out;
  for (int k = 0; k < count; ++k) {
    cv::Mat m(size, CV_8UC3);
    for (auto it = m.begin<cv::Vec3b>(); it != m.end<cv::Vec3b>(); ++it) (*it) = cv::Vec3b(level(rng), level(rng), level(rng));
    out.push_back(m);
  }
  return out;
}

using test::max_level_difference;

cv::Mat reference(TextureMethod method, const cv::Mat& n, const std::vector<cv::Mat>& faces, const std::vector<float>& w, double threshold) {
  return test::reference_texture_rule(method, n, faces, w, threshold);
}

cv::Mat run(TextureMethod method, const cv::Mat& n, const std::vector<cv::Mat>& faces, const std::vector<float>& w, double threshold = 8) {
  TextureBlendOptions o;
  o.method = method;
  o.emphasis_threshold = threshold;
  cv::Mat out;
  blend_texture_rule(n, faces, w, o, &out);
  return out;
}

TEST(TextureRules, EachRuleMatchesItsFormulaOnHandMadeTextures) {
  auto tex = random_textures(12, {37, 23}, 7);
  const cv::Mat n = tex[0];
  const std::vector<cv::Mat> faces(tex.begin() + 1, tex.end());
  const std::vector<std::vector<float>> weight_sets = {
      {0.3f, 0, 0, 0.9f, 0, 0, 0, 0, 0, 0, 0.25f},
      {1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1},  // diff saturates hard here
      {0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f, 0.7f, 0.8f, 0.9f, 1.0f, 0.05f},
      {0, 0, 0, 0, 0, 0.5f, 0, 0, 0, 0, 0},
  };
  for (const auto& w : weight_sets) {
    for (TextureMethod m : {TextureMethod::rgb, TextureMethod::diff, TextureMethod::emphasis}) {
      // A high threshold on random textures leaves a mix of wrinkle and plain pixels.
      const double threshold = m == TextureMethod::emphasis ? 60 : 8;
      EXPECT_LE(max_level_difference(run(m, n, faces, w, threshold), reference(m, n, faces, w, threshold)), 1.0)
          << to_string(m) << " weights[0]=" << w[0];
    }
  }
}

TEST(TextureRules, ZeroWeightsGiveTheNeutralExactly) {
  auto tex = random_textures(4, {33, 17}, 11);
  const std::vector<cv::Mat> faces(tex.begin() + 1, tex.end());
  for (TextureMethod m : {TextureMethod::rgb, TextureMethod::diff, TextureMethod::emphasis}) {
    EXPECT_EQ(max_level_difference(run(m, tex[0], faces, {0, 0, 0}), tex[0]), 0.0) << to_string(m);
  }
}

TEST(TextureRules, DiffWithOneWeightOfOneGivesThatFaceExactly) {
  auto tex = random_textures(6, {41, 19}, 3);
  const std::vector<cv::Mat> faces(tex.begin() + 1, tex.end());
  for (std::size_t i = 0; i < faces.size(); ++i) {
    std::vector<float> w(faces.size(), 0.0f);
    w[i] = 1.0f;
    EXPECT_EQ(max_level_difference(run(TextureMethod::diff, tex[0], faces, w), faces[i]), 0.0) << "face " << i;
  }
}

TEST(TextureRules, RgbWithOneWeightIsTheLinearMix) {
  auto tex = random_textures(3, {29, 13}, 5);
  const std::vector<cv::Mat> faces(tex.begin() + 1, tex.end());
  for (float r : {0.0f, 0.2f, 0.5f, 0.77f, 1.0f}) {
    cv::Mat expected;
    cv::addWeighted(faces[1], r, tex[0], 1.0 - r, 0.0, expected);  // R r_i + (1 - R) r_n
    EXPECT_LE(max_level_difference(run(TextureMethod::rgb, tex[0], faces, {0, r}), expected), 1.0) << "R = " << r;
  }
}

// Emphasis leaves every pixel the faces do not wrinkle exactly the neutral's, and takes the rgb
// value where they do.
TEST(TextureRules, EmphasisChangesOnlyWrinklePixels) {
  cv::Mat n(20, 40, CV_8UC3, cv::Scalar(120, 130, 140));
  cv::Mat face = n.clone();
  face(cv::Rect(5, 5, 10, 3)).setTo(cv::Scalar(60, 60, 60));     // a dark line: luminance drops ~70
  face(cv::Rect(20, 10, 10, 5)).setTo(cv::Scalar(123, 133, 143)); // +3 levels: below the threshold
  const cv::Mat out = run(TextureMethod::emphasis, n, {face}, {0.6f}, 8);
  cv::Mat changed;
  cv::absdiff(out, n, changed);
  cv::cvtColor(changed, changed, cv::COLOR_BGR2GRAY);
  EXPECT_EQ(cv::countNonZero(changed), 30);  // exactly the 10x3 line
  // rgb with one weight 0.6: 0.6 * 60 + 0.4 * 120 = 84.
  EXPECT_NEAR(out.at<cv::Vec3b>(6, 8)[0], 84, 1);
}

TEST(TextureRules, RefusesBadWeightsAndMismatchedSizes) {
  auto tex = random_textures(3, {16, 16}, 1);
  const std::vector<cv::Mat> faces(tex.begin() + 1, tex.end());
  cv::Mat out;
  TextureBlendOptions o;
  for (float bad : {-0.1f, 1.01f, std::nanf("")}) {
    try {
      blend_texture_rule(tex[0], faces, std::vector<float>{0.5f, bad}, o, &out);
      ADD_FAILURE() << "weight " << bad << " was accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::usage);
    }
  }
  std::vector<cv::Mat> wrong = faces;
  cv::resize(wrong[1], wrong[1], {8, 8});
  try {
    blend_texture_rule(tex[0], wrong, std::vector<float>{0.5f, 0.5f}, o, &out);
    ADD_FAILURE() << "textures of two sizes were accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::inconsistent);
  }
  o.emphasis_threshold = -1;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_FALSE(why.empty());
}

}  // namespace
}  // namespace facecap::blend

// Both builds of the kernel (SSE2 baseline and AVX2, texture_kernel.h) compute the same rows: the
// rule tests above exercise only the one this CPU picks.
#include "../../blend/src/texture_kernel.h"

namespace facecap::blend {
namespace {

TEST(TextureRules, BaselineAndAvx2KernelsAgree) {
#if !defined(FACECAP_HAVE_AVX2_KERNEL)
  GTEST_SKIP() << "this build has no AVX2 kernel";
#else
  if (!cv::checkHardwareSupport(CV_CPU_AVX2) || !cv::checkHardwareSupport(CV_CPU_FMA3)) GTEST_SKIP() << "no AVX2 on this CPU";
  auto tex = random_textures(5, {203, 1}, 9);  // one row of 609 bytes: vector body and tail
  cv::Mat mask(1, 609, CV_8U);
  for (int x = 0; x < 609; ++x) mask.at<uchar>(0, x) = (x / 3) % 3 ? 0xFF : 0;
  const std::vector<detail::Term> terms = {{tex[1].ptr<uchar>(), 0.7f, nullptr},
                                           {tex[2].ptr<uchar>(), 0.45f, mask.ptr<uchar>()},
                                           {tex[3].ptr<uchar>(), 1.0f, nullptr},
                                           {tex[4].ptr<uchar>(), 0.05f, nullptr}};
  cv::Mat a(1, 609, CV_8U), b(1, 609, CV_8U);
  detail::weighted_sum_row_baseline(tex[0].ptr<uchar>(), -1.2f, terms.data(), 4, a.ptr<uchar>(), 609);
  detail::weighted_sum_row_avx2(tex[0].ptr<uchar>(), -1.2f, terms.data(), 4, b.ptr<uchar>(), 609);
  // FMA rounds once where SSE2 multiplies then adds: at most one level apart, and rarely.
  EXPECT_LE(cv::norm(a, b, cv::NORM_INF), 1.0);
  EXPECT_LE(cv::countNonZero(a != b), 6);
#endif
}

}  // namespace
}  // namespace facecap::blend
