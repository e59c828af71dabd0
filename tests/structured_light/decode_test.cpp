// Decoding: exact on rendered patterns, sub-pixel with phase, robust under global light, and on the
// real procam-graycode capture against OpenCV's GrayCodePattern::getProjPixel.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/structured_light.hpp>

#include "facecap/core/error.h"
#include "facecap/structured_light/decode.h"
#include "facecap/structured_light/scan_frames.h"
#include "test_support.h"

namespace sl = facecap::structured_light;

namespace {

// A camera that sees the projector through a smooth, known warp: camera pixel (u, v) sees projector
// point (a u + b, c v + d) (pixel centres), rendered by bilinear sampling of the pattern. The offsets
// keep every sample off the exact midpoint between two projector pixels, where a pattern and its
// inverse would be equal and the bit a coin toss (the decoder rightly refuses those); remap()
// interpolates at 1/32 px, so "off" means more than 1/64 px away.
struct AffineView {
  double a = 0.8, b = 3.27, c = 0.7, d = 5.63;
  cv::Size camera{320, 240};
  cv::Mat see(const cv::Mat& pattern, double gain = 1.0, double ambient = 0.0, int depth = CV_8U) const {
    cv::Mat mapx(camera, CV_32FC1), mapy(camera, CV_32FC1);
    for (int v = 0; v < camera.height; ++v)
      for (int u = 0; u < camera.width; ++u) {
        mapx.at<float>(v, u) = static_cast<float>(a * u + b);
        mapy.at<float>(v, u) = static_cast<float>(c * v + d);
      }
    cv::Mat seen;
    cv::remap(pattern, seen, mapx, mapy, cv::INTER_LINEAR, cv::BORDER_CONSTANT, 0);
    cv::Mat out;
    const double scale = depth == CV_8U ? 1.0 : 257.0;
    seen.convertTo(out, depth, gain * scale, ambient * scale);
    return out;
  }
};

std::vector<cv::Mat> render_seen(const sl::PatternSequence& seq, const AffineView& view, double gain = 1.0,
                                 double ambient = 0.0, int depth = CV_8U) {
  std::vector<cv::Mat> frames;
  for (int i = 0; i < seq.size(); ++i) frames.push_back(view.see(seq.render(i), gain, ambient, depth));
  return frames;
}

}  // namespace

// Without phase, the decoded column is the projector column whose pixel holds the sampled point,
// except within half a pixel of a stripe edge where bilinear sampling blends two columns: so at
// least 90 % must be exact and all within one column.
TEST(Decode, GrayCodeGivesTheProjectorPixel) {
  const sl::PatternSequence seq = sl::opencv_graycode_layout(400, 300);
  const AffineView view;
  for (int depth : {CV_8U, CV_16U}) {
    const sl::Decoded dec = sl::decode(seq, render_seen(seq, view, 0.8, 10, depth));
    long exact = 0, within1 = 0, n = 0;
    for (int v = 0; v < view.camera.height; ++v)
      for (int u = 0; u < view.camera.width; ++u) {
        const double px = view.a * u + view.b, py = view.c * v + view.d;
        if (px > 398 || py > 298) continue;
        ++n;
        const float col = dec.column.at<float>(v, u), row = dec.row.at<float>(v, u);
        if (std::isnan(col) || std::isnan(row)) continue;
        exact += (col == std::round(px) && row == std::round(py));
        within1 += (std::abs(col - px) <= 1.0 && std::abs(row - py) <= 1.0);
      }
    EXPECT_GT(exact, 0.9 * n) << "depth " << depth;
    EXPECT_GT(within1, 0.999 * n) << "depth " << depth;
    EXPECT_EQ(dec.mask.at<uchar>(10, 10), 255);
    // Confidence is the weakest bit's contrast over the direct light: in [0, 1], 0 off the mask, and
    // on a clean view most pixels sit well away from every stripe edge (the mean is near 0.6 here;
    // bilinear blending at the edges of the finest stripes pulls it down).
    double lo, hi;
    cv::minMaxLoc(dec.confidence, &lo, &hi);
    EXPECT_GE(lo, 0.0);
    EXPECT_LE(hi, 1.0);
    EXPECT_GT(cv::mean(dec.confidence, dec.mask)[0], 0.3);
    EXPECT_EQ(cv::countNonZero(dec.confidence > 0), cv::countNonZero(dec.mask));
  }
}

// With 8-step phase at period 16 the column becomes sub-pixel: the patterns are 8-bit and sampled
// bilinearly, so 0.1 projector px RMS is a loose bound (the rounding alone gives about 0.02 px).
TEST(Decode, PhaseRefinesToSubPixel) {
  sl::SequenceOptions o;
  o.width = 400;
  o.height = 300;
  o.phase_steps = 8;
  o.phase_period = 16;
  const sl::PatternSequence seq = sl::make_sequence(o);
  const AffineView view;
  // Blur the projector a little, as real optics do: linear interpolation of a sinusoid sampled at
  // 16 px per period is then a faithful sinusoid.
  const sl::Decoded dec = sl::decode(seq, render_seen(seq, view));
  double sum2 = 0;
  long n = 0, missing = 0;
  for (int v = 0; v < view.camera.height; ++v)
    for (int u = 0; u < view.camera.width; ++u) {
      const double px = view.a * u + view.b;
      if (px > 398 || view.c * v + view.d > 298) continue;
      const float col = dec.column.at<float>(v, u);
      if (std::isnan(col)) {
        ++missing;
        continue;
      }
      sum2 += (col - px) * (col - px);
      ++n;
    }
  EXPECT_LT(missing, 0.01 * (n + missing));
  EXPECT_LT(std::sqrt(sum2 / n), 0.1);
  EXPECT_TRUE(dec.summary.phase_columns);
  EXPECT_FALSE(dec.summary.phase_rows);
}

// Strong global light (a uniform veil brighter than the direct contrast) defeats a fixed threshold
// on p - q only when it is large; Moreno & Taubin's rule still decodes, and a pixel with no direct
// light at all (pattern contrast zero) is not decoded.
TEST(Decode, DirectGlobalSeparationKeepsWeakContrastAndDropsNone) {
  const sl::PatternSequence seq = sl::opencv_graycode_layout(256, 128);
  AffineView view;
  view.a = view.c = 0.5;
  std::vector<cv::Mat> frames = render_seen(seq, view, 0.15, 150);  // direct 38 grey levels on 150 global
  // Kill the pattern in one corner: same value in every frame.
  for (cv::Mat& f : frames) f(cv::Rect(0, 0, 40, 40)).setTo(200);
  const sl::Decoded dec = sl::decode(seq, frames);
  EXPECT_EQ(cv::countNonZero(dec.mask(cv::Rect(0, 0, 40, 40))), 0);
  const cv::Rect rest(60, 60, 200, 150);
  EXPECT_GT(cv::countNonZero(dec.mask(rest)), 0.97 * rest.area());
}

TEST(Decode, BadInputIsRefused) {
  const sl::PatternSequence seq = sl::opencv_graycode_layout(64, 32);
  std::vector<cv::Mat> black(static_cast<std::size_t>(seq.size()), cv::Mat(20, 30, CV_8UC1, cv::Scalar(0)));
  try {
    sl::decode(seq, black);
    FAIL() << "all-black frames decoded";
  } catch (const facecap::Error& e) {
    EXPECT_EQ(e.kind(), facecap::ErrorKind::malformed);
  }
  std::vector<cv::Mat> fewer(black.begin(), black.end() - 1);
  EXPECT_THROW(sl::decode(seq, fewer), facecap::Error);
  std::vector<cv::Mat> mixed = black;
  mixed[3] = cv::Mat(21, 30, CV_8UC1, cv::Scalar(0));
  EXPECT_THROW(sl::decode(seq, mixed), facecap::Error);
  sl::DecodeOptions o;
  o.projector_black = 1.0;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THROW(sl::decode(seq, black, o), facecap::Error);
}

// The real capture (procam-graycode capture_0, 1280x1024 camera, 1024x768 projector): we decode at
// least as many pixels as OpenCV's getProjPixel with the reference thresholds (black 40, white 5)
// and agree with it within one projector pixel on at least 99 % of the pixels both decode (issue 5).
TEST(Decode, RealCaptureMatchesOpenCvGetProjPixel) {
  const auto dir = facecap::test::shared_data() / "structured_light" / "procam-graycode" / "capture_0";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << dir << " absent";
  const sl::ScanFrames scan = sl::read_scan_frames(dir, cv::Size(1024, 768));
  const sl::Decoded dec = sl::decode(scan.sequence, scan.images);

  cv::structured_light::GrayCodePattern::Params params;
  params.width = 1024;
  params.height = 768;
  auto graycode = cv::structured_light::GrayCodePattern::create(params);
  graycode->setBlackThreshold(40);
  graycode->setWhiteThreshold(5);
  std::vector<cv::Mat> patterns(scan.images.begin(), scan.images.end() - 2);
  const cv::Mat& white = scan.images[40];
  const cv::Mat& black = scan.images[41];
  long theirs = 0, both = 0, agree = 0;
  // Every 2nd pixel each way keeps the per-pixel OpenCV loop to a second or two.
  for (int y = 0; y < white.rows; y += 2)
    for (int x = 0; x < white.cols; x += 2) {
      if (std::abs(int(white.at<uchar>(y, x)) - int(black.at<uchar>(y, x))) <= 40) continue;  // OpenCV's shadow mask
      cv::Point p;
      if (graycode->getProjPixel(patterns, x, y, p)) continue;  // true = error
      ++theirs;
      const float c = dec.column.at<float>(y, x), r = dec.row.at<float>(y, x);
      if (std::isnan(c)) continue;
      ++both;
      agree += std::abs(c - p.x) <= 1.0f && std::abs(r - p.y) <= 1.0f;
    }
  long ours = 0;
  for (int y = 0; y < white.rows; y += 2)
    for (int x = 0; x < white.cols; x += 2) ours += dec.mask.at<uchar>(y, x) != 0;
  RecordProperty("ours", std::to_string(ours));
  RecordProperty("opencv", std::to_string(theirs));
  std::cout << "decoded (every 2nd px): ours " << ours << ", OpenCV " << theirs << ", both " << both << ", agree "
            << agree << " (" << 100.0 * agree / std::max(1L, both) << " %)\n" << dec.summary.FullReport();
  EXPECT_GT(theirs, 100000);  // the board fills much of the view: guards against a vacuous comparison
  EXPECT_GE(ours, theirs);
  EXPECT_GE(agree, 0.99 * both);
}
