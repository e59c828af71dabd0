// Decoding: exact on rendered patterns, sub-pixel with phase, robust under global light, and on the
// real procam-graycode capture against OpenCV's GrayCodePattern::getProjPixel.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "facecap/core/error.h"
#include "facecap/structured_light/decode.h"
#include "facecap/structured_light/scan_frames.h"
#include "opencv_graycode_reference.h"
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
  EXPECT_EQ(facecap::test::thrown_kind([&] { sl::decode(seq, fewer); }), facecap::ErrorKind::inconsistent);
  std::vector<cv::Mat> mixed = black;
  mixed[3] = cv::Mat(21, 30, CV_8UC1, cv::Scalar(0));
  EXPECT_EQ(facecap::test::thrown_kind([&] { sl::decode(seq, mixed); }), facecap::ErrorKind::inconsistent);
  sl::DecodeOptions o;
  o.projector_black = 1.0;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(facecap::test::thrown_kind([&] { sl::decode(seq, black, o); }), facecap::ErrorKind::usage);
}

namespace {

// The rule of decode.h written plainly, one pixel at a time, for Gray code without phase and a
// projector black of 0: what the decoder's vectorised kernels (fused passes, fast path, Gray code
// split over two 8-bit lanes) must reproduce exactly.
struct Reference {
  cv::Mat column, row, mask, confidence, white;
};

template <typename T>
Reference decode_plainly(const sl::PatternSequence& seq, const std::vector<cv::Mat>& frames, const sl::DecodeOptions& o) {
  const double scale = sizeof(T) == 1 ? 1.0 : 65535.0 / 255.0;
  const int min_white_black = static_cast<int>(std::ceil(o.min_white_black * scale));
  const int min_direct = static_cast<int>(std::ceil(o.min_direct * scale));
  const int min_contrast = static_cast<int>(std::max(1.0, std::ceil(o.min_bit_contrast * scale)));
  const int top = sizeof(T) == 1 ? 255 : 65535;
  struct Dir {
    int bits, extent;
    std::vector<int> p, q;  // most significant plane first
  };
  std::vector<Dir> dirs;
  for (bool columns : {true, false}) {
    Dir d{columns ? seq.column_bits() : seq.row_bits(), columns ? seq.width() : seq.height(), {}, {}};
    const auto kind = columns ? sl::PatternKind::gray_column : sl::PatternKind::gray_row;
    for (int b = d.bits - 1; b >= 0; --b) {
      d.p.push_back(seq.find(kind, b, false));
      d.q.push_back(seq.find(kind, b, true));
    }
    dirs.push_back(d);
  }
  std::vector<int> hf;  // the finest planes of each direction and their inverses
  for (const Dir& d : dirs)
    for (int k = d.bits - std::min(d.bits, o.direct_light_planes); k < d.bits; ++k) {
      hf.push_back(d.p[static_cast<std::size_t>(k)]);
      hf.push_back(d.q[static_cast<std::size_t>(k)]);
    }
  const int white_index = seq.find(sl::PatternKind::white), black_index = seq.find(sl::PatternKind::black);
  const cv::Size size = frames.front().size();
  Reference r{cv::Mat(size, CV_32F), cv::Mat(size, CV_32F), cv::Mat(size, CV_8U), cv::Mat(size, CV_32F),
              cv::Mat(size, frames.front().type())};
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      auto at = [&](int frame) { return static_cast<int>(frames[static_cast<std::size_t>(frame)].at<T>(y, x)); };
      const Dir& first = dirs[0].bits > 0 ? dirs[0] : dirs[1];
      const int wh = white_index >= 0 ? at(white_index) : std::max(at(first.p[0]), at(first.q[0]));
      const int amb = white_index >= 0 ? at(black_index) : 0;
      int hi = 0, lo = top;
      for (int f : hf) {
        hi = std::max(hi, at(f));
        lo = std::min(lo, at(f));
      }
      const int h = std::max(0, hi - amb), l = std::max(0, lo - amb);
      const int direct = h - l, global = 2 * l;  // b = 0
      const bool strong = direct > global;
      const int d = std::min(direct + amb, top), g = std::min(global + amb, top);
      bool good = direct >= min_direct && wh - amb >= min_white_black;
      int margin = top;
      float position[2] = {nan, nan};
      for (int i = 0; i < 2; ++i) {
        const Dir& D = dirs[static_cast<std::size_t>(i)];
        if (D.bits == 0) continue;
        int code = 0, faint = 0;
        bool certain = true;
        for (int k = 0; k < D.bits; ++k) {
          const int p = at(D.p[static_cast<std::size_t>(k)]), q = at(D.q[static_cast<std::size_t>(k)]);
          int bit;
          if (strong) {
            bit = p > q;  // p == q is a faint bit, not an uncertain one
            faint += std::abs(p - q) < min_contrast;
          } else {
            const bool is0 = p <= d && q >= g, is1 = p >= g && q <= d;
            bit = !is0 && is1;
            certain = certain && (is0 || is1);
          }
          margin = std::min(margin, std::abs(p - q));
          code = code << 1 | bit;
        }
        int binary = 0;
        for (int b = D.bits - 1, acc = 0; b >= 0; --b) binary |= (acc ^= code >> b & 1) << b;
        good = good && certain && faint <= 1 && binary < D.extent;
        position[i] = static_cast<float>(binary);
      }
      r.mask.at<uchar>(y, x) = good ? 255 : 0;
      r.column.at<float>(y, x) = good && dirs[0].bits > 0 ? position[0] : nan;
      r.row.at<float>(y, x) = good && dirs[1].bits > 0 ? position[1] : nan;
      r.confidence.at<float>(y, x) =
          good ? std::min(1.0f, static_cast<float>(margin) / std::max(1.0f, static_cast<float>(d - amb))) : 0.0f;
      r.white.at<T>(y, x) = static_cast<T>(wh);
    }
  return r;
}

// Bit for bit, NaN equal to NaN.
long differing(const cv::Mat& a, const cv::Mat& b) {
  const cv::Mat ca = a.reshape(1, 1), cb = b.reshape(1, 1);
  long n = 0;
  for (int i = 0; i < static_cast<int>(ca.total() * ca.elemSize()); ++i) n += ca.data[i] != cb.data[i];
  return n;
}

// Every version of the decoder's kernels this CPU runs (through dispatch only the widest would be
// checked: AVX2 and SSE2 here, AVX-512 on a machine that has it).
std::vector<sl::DecodeKernels> kernels_here() {
  std::vector<sl::DecodeKernels> here;
  for (auto k : {sl::DecodeKernels::avx512, sl::DecodeKernels::avx2, sl::DecodeKernels::sse2})
    if (sl::kernels_supported(k)) here.push_back(k);
  return here;
}

std::string name_of(sl::DecodeKernels k) {
  return k == sl::DecodeKernels::avx512 ? "AVX-512" : k == sl::DecodeKernels::avx2 ? "AVX2" : "SSE2";
}

// Every output map of `got` equals `want`'s, bit for bit (Decoded, or the plain rule's Reference).
template <typename Want>
void expect_same_maps(const sl::Decoded& got, const Want& want, const std::string& where) {
  EXPECT_EQ(differing(got.mask, want.mask), 0) << where;
  EXPECT_EQ(differing(got.column, want.column), 0) << where;
  EXPECT_EQ(differing(got.row, want.row), 0) << where;
  EXPECT_EQ(differing(got.confidence, want.confidence), 0) << where;
  EXPECT_EQ(differing(got.white, want.white), 0) << where;
}

void expect_same_as_plain(const sl::PatternSequence& seq, const std::vector<cv::Mat>& frames,
                          const sl::DecodeOptions& options, const std::string& what) {
  const Reference ref = frames.front().depth() == CV_8U ? decode_plainly<std::uint8_t>(seq, frames, options)
                                                        : decode_plainly<std::uint16_t>(seq, frames, options);
  for (sl::DecodeKernels k : kernels_here()) {
    sl::DecodeOptions o = options;
    o.kernels = k;
    const sl::Decoded dec = sl::decode(seq, frames, o);
    const std::string where = what + ", " + name_of(k);
    expect_same_maps(dec, ref, where);
    EXPECT_EQ(dec.summary.decoded, cv::countNonZero(ref.mask)) << where;
    // Not vacuous: part decodes and part does not.
    EXPECT_GT(dec.summary.decoded, 0) << where;
    EXPECT_LT(dec.summary.decoded, static_cast<long>(ref.mask.total())) << where;
  }
}

// Noisy frames with a veil of global light over the right third (where the slower branch of the rule
// decides: global light above the direct), a dead patch, and a width that is no multiple of any
// register (the partial last register of every row).
std::vector<cv::Mat> messy_frames(const sl::PatternSequence& seq, int depth) {
  AffineView view;
  view.camera = cv::Size(333, 97);
  std::vector<cv::Mat> frames = render_seen(seq, view, 0.7, 12);
  cv::RNG rng(5);
  const cv::Rect veil(222, 0, 111, 97);
  for (cv::Mat& f : frames) {
    cv::Mat noisy;
    f.convertTo(noisy, CV_32F);
    cv::Mat n(f.size(), CV_32F);
    rng.fill(n, cv::RNG::NORMAL, 0, 2.0);
    noisy += n;
    noisy(veil) = noisy(veil) * 0.3 + 120;
    noisy(cv::Rect(10, 10, 20, 20)).setTo(90);
    noisy.convertTo(f, depth, depth == CV_8U ? 1.0 : 257.0);
  }
  return frames;
}

}  // namespace

// The real capture (procam-graycode capture_0, 1280x1024 camera, 1024x768 projector): we decode at
// least as many pixels as OpenCV's getProjPixel with the reference thresholds (black 40, white 5)
// and agree with it within one projector pixel on at least 99 % of the pixels both decode.
TEST(Decode, RealCaptureMatchesOpenCvGetProjPixel) {
  FACECAP_SKIP_WITHOUT_SHARED_DATA("structured_light/procam-graycode/capture_0");
  const auto dir = facecap::test::shared_data() / "structured_light" / "procam-graycode" / "capture_0";
  const sl::ScanFrames scan = sl::read_scan_frames(dir, cv::Size(1024, 768));
  const sl::Decoded dec = sl::decode(scan.sequence, scan.images);

  const facecap::test::OpenCvGrayCodeReference opencv(scan, cv::Size(1024, 768));
  long theirs = 0, both = 0, agree = 0;
  // Every 2nd pixel each way keeps the per-pixel OpenCV loop to a second or two.
  for (int y = 0; y < opencv.camera_size().height; y += 2)
    for (int x = 0; x < opencv.camera_size().width; x += 2) {
      const std::optional<cv::Point> p = opencv.projector_pixel(x, y);
      if (!p) continue;
      ++theirs;
      const float c = dec.column.at<float>(y, x), r = dec.row.at<float>(y, x);
      if (std::isnan(c)) continue;
      ++both;
      agree += std::abs(c - p->x) <= 1.0f && std::abs(r - p->y) <= 1.0f;
    }
  long ours = 0;
  for (int y = 0; y < dec.mask.rows; y += 2)
    for (int x = 0; x < dec.mask.cols; x += 2) ours += dec.mask.at<uchar>(y, x) != 0;
  RecordProperty("ours", std::to_string(ours));
  RecordProperty("opencv", std::to_string(theirs));
  std::cout << "decoded (every 2nd px): ours " << ours << ", OpenCV " << theirs << ", both " << both << ", agree "
            << agree << " (" << 100.0 * agree / std::max(1L, both) << " %)\n" << dec.summary.FullReport();
  EXPECT_GT(theirs, 100000);  // the board fills much of the view: guards against a vacuous comparison
  EXPECT_GE(ours, theirs);
  EXPECT_GE(agree, 0.99 * both);
  // And the vectorised kernels give exactly what the plain rule gives, on every pixel of the real
  // frames (checked here to load the 42 PNGs only once).
  expect_same_as_plain(scan.sequence, scan.images, {}, "procam-graycode capture_0");
}

TEST(Decode, KernelsMatchThePlainRuleExactly) {
  const sl::PatternSequence seq = sl::opencv_graycode_layout(400, 300);
  sl::SequenceOptions no_white_black;
  no_white_black.width = 300;
  no_white_black.height = 200;
  no_white_black.white_black = false;
  const sl::PatternSequence bare = sl::make_sequence(no_white_black);
  sl::SequenceOptions columns_only;
  columns_only.width = 640;
  columns_only.height = 100;
  columns_only.gray_rows = false;
  const sl::PatternSequence columns = sl::make_sequence(columns_only);
  sl::DecodeOptions strict;
  strict.min_bit_contrast = 9;
  strict.direct_light_planes = 2;
  strict.min_white_black = 40;
  for (int depth : {CV_8U, CV_16U}) {
    const std::string d = depth == CV_8U ? " 8-bit" : " 16-bit";
    expect_same_as_plain(seq, messy_frames(seq, depth), {}, "defaults" + d);
    expect_same_as_plain(seq, messy_frames(seq, depth), strict, "strict thresholds" + d);
    expect_same_as_plain(bare, messy_frames(bare, depth), {}, "no white and black" + d);
    expect_same_as_plain(columns, messy_frames(columns, depth), {}, "columns only" + d);
  }
}

// Every version the CPU runs at least SSE2, the baseline; the widest one is what dispatch picks.
TEST(Decode, KernelVersionsAreNamedAndChecked) {
  EXPECT_TRUE(sl::kernels_supported(sl::DecodeKernels::sse2));
  EXPECT_TRUE(sl::kernels_supported(sl::DecodeKernels::automatic));
  EXPECT_FALSE(kernels_here().empty());
  // A version the CPU lacks is refused rather than run (an illegal instruction would be a crash).
  for (auto k : {sl::DecodeKernels::avx512, sl::DecodeKernels::avx2}) {
    sl::DecodeOptions o;
    o.kernels = k;
    std::string why;
    EXPECT_EQ(o.IsValid(&why), sl::kernels_supported(k)) << name_of(k);
  }
}

// A 400x320 projector's Gray code with 8-step phase (period 16) on columns and rows.
sl::PatternSequence phase_both_ways() {
  sl::SequenceOptions o;
  o.width = 400;
  o.height = 320;
  o.phase_steps = 8;
  o.phase_period = 16;
  o.phase_rows = true;
  return sl::make_sequence(o);
}

// What the plain rule does not cover (phase, a projector black above 0: the float separation)
// each version must still do identically, bit for bit.
TEST(Decode, KernelVersionsAgreeWithPhaseAndProjectorBlack) {
  const sl::PatternSequence seq = phase_both_ways();
  sl::DecodeOptions black;
  black.projector_black = 0.1;
  for (int depth : {CV_8U, CV_16U}) {
    const std::vector<cv::Mat> frames = messy_frames(seq, depth);
    for (const sl::DecodeOptions& options : {sl::DecodeOptions{}, black}) {
      const std::string what = std::string(depth == CV_8U ? "8-bit" : "16-bit") +
                               (options.projector_black > 0 ? ", projector black 0.1" : ", black 0");
      sl::DecodeOptions o = options;
      o.kernels = sl::DecodeKernels::sse2;
      const sl::Decoded baseline = sl::decode(seq, frames, o);
      EXPECT_GT(baseline.summary.decoded, 0) << what;
      for (sl::DecodeKernels k : kernels_here()) {
        o.kernels = k;
        const sl::Decoded dec = sl::decode(seq, frames, o);
        const std::string where = what + ", " + name_of(k);
        expect_same_maps(dec, baseline, where);
        EXPECT_EQ(dec.summary.phase_rejected, baseline.summary.phase_rejected) << where;
      }
    }
  }
}

// The summary's counts sort every camera pixel into one category. With phase in both directions, a
// pixel whose phase is rejected in both used to count twice as phase-rejected, which drove
// `uncertain` (the rest) below zero.
TEST(Decode, SummaryCountsEachPixelOnceWithPhaseInBothDirections) {
  const sl::PatternSequence seq = phase_both_ways();
  const AffineView view;
  std::vector<cv::Mat> frames = render_seen(seq, view);
  // A patch where the phase frames show no modulation at all (every step the same mid grey) while
  // the Gray code is intact: the Gray code decodes there, the phase is too weak in both directions.
  const cv::Rect patch(100, 80, 60, 50);
  for (int i = 0; i < seq.size(); ++i)
    if (seq.frame(i).kind == sl::PatternKind::phase_column || seq.frame(i).kind == sl::PatternKind::phase_row)
      frames[static_cast<std::size_t>(i)](patch).setTo(128);
  const sl::Decoded dec = sl::decode(seq, frames);
  const sl::DecodeSummary& s = dec.summary;
  EXPECT_EQ(cv::countNonZero(dec.mask(patch)), 0);
  // The patch's pixels are phase-rejected once each (the rest of the view decodes cleanly, so only
  // a few stripe-edge pixels outside it may add to the count).
  EXPECT_GE(s.phase_rejected, patch.area());
  EXPECT_LT(s.phase_rejected, patch.area() + patch.area() / 10);
  EXPECT_GE(s.uncertain, 0);
  EXPECT_GE(s.shadowed, 0);
  EXPECT_EQ(s.decoded + s.shadowed + s.uncertain + s.out_of_range + s.phase_rejected + s.inconsistent,
            static_cast<long>(view.camera.area()));
}
