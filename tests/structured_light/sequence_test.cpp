// Pattern sequences: OpenCV's Gray-code layout pixel for pixel, phase patterns, sequence.json,
// and the raw scan folder with its bad inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/structured_light.hpp>

#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "facecap/structured_light/scan_frames.h"
#include "facecap/structured_light/sequence.h"
#include "test_support.h"

namespace sl = facecap::structured_light;
using facecap::Error;
using facecap::ErrorKind;

namespace {

// Runs `f` and returns the kind of facecap::Error it throws (fails the test if it throws nothing).
template <typename F>
ErrorKind error_kind_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.kind();
  }
  ADD_FAILURE() << "no facecap::Error thrown";
  return ErrorKind::internal;
}

}  // namespace

// Our default layout must be OpenCV's GrayCodePattern::generate() followed by white and black,
// pixel for pixel, so real OpenCV captures decode as they are. An odd size checks that the bit
// counts and codes follow OpenCV for widths that are not powers of two.
TEST(Sequence, MatchesOpenCvGrayCodePatternPixelForPixel) {
  for (const cv::Size size : {cv::Size(1024, 768), cv::Size(100, 37)}) {
    cv::structured_light::GrayCodePattern::Params params;
    params.width = size.width;
    params.height = size.height;
    auto graycode = cv::structured_light::GrayCodePattern::create(params);
    std::vector<cv::Mat> expected;
    ASSERT_TRUE(graycode->generate(expected));
    cv::Mat white, black;
    graycode->getImagesForShadowMasks(black, white);
    expected.push_back(white);
    expected.push_back(black);

    const sl::PatternSequence seq = sl::opencv_graycode_layout(size.width, size.height);
    ASSERT_EQ(seq.size(), static_cast<int>(expected.size())) << size;
    for (int i = 0; i < seq.size(); ++i) {
      const cv::Mat ours = seq.render(i);
      ASSERT_EQ(ours.size(), size);
      ASSERT_EQ(cv::norm(ours, expected[static_cast<std::size_t>(i)], cv::NORM_INF), 0.0)
          << "frame " << i << " of " << size;
    }
  }
  EXPECT_EQ(sl::opencv_graycode_layout(1024, 768).size(), 42);
}

// Each Gray frame and its inverse are complements, and reading the bit planes back at any column
// gives that column (the code is a bijection on 0..width-1).
TEST(Sequence, GrayPlanesCodeEveryColumnAndRow) {
  const sl::PatternSequence seq = sl::opencv_graycode_layout(300, 200);
  for (int x = 0; x < 300; x += 7) {
    int gray = 0;
    for (int b = 0; b < seq.column_bits(); ++b) {
      const cv::Mat p = seq.render(seq.find(sl::PatternKind::gray_column, b, false));
      const cv::Mat n = seq.render(seq.find(sl::PatternKind::gray_column, b, true));
      ASSERT_EQ(int(p.at<uchar>(5, x)) + int(n.at<uchar>(5, x)), 255);
      if (p.at<uchar>(5, x)) gray |= 1 << b;
    }
    int binary = gray;
    for (int s = 1; s < 16; s <<= 1) binary ^= binary >> s;
    EXPECT_EQ(binary, x);
  }
  const cv::Mat row_msb = seq.render(seq.find(sl::PatternKind::gray_row, seq.row_bits() - 1, false));
  EXPECT_EQ(row_msb.at<uchar>(0, 0), 0);    // rows 0..127 have Gray MSB 0
  EXPECT_EQ(row_msb.at<uchar>(199, 0), 255);
}

// N-step phase frames: the phase recovered by the standard N-step formula at a pixel centre is the
// column's phase 2 pi x / P (up to 8-bit rounding of the patterns: 0.5 / 127.5 rad at worst).
TEST(Sequence, PhaseFramesEncodeTheColumnPhase) {
  sl::SequenceOptions o;
  o.width = 912;
  o.height = 570;
  o.phase_steps = 4;
  o.phase_period = 19;  // 912 = 48 * 19
  const sl::PatternSequence seq = sl::make_sequence(o);
  EXPECT_EQ(seq.size(), 2 * 10 + 2 * 10 + 2 + 4);
  EXPECT_EQ(seq.phase_column_steps(), 4);
  std::vector<cv::Mat> frames;
  for (int n = 0; n < 4; ++n) frames.push_back(seq.render(seq.find(sl::PatternKind::phase_column, -1, false, n)));
  for (int x = 0; x < 912; x += 5) {
    double s = 0, c = 0;
    for (int n = 0; n < 4; ++n) {
      const double v = frames[static_cast<std::size_t>(n)].at<uchar>(3, x);
      s += v * std::sin(2 * M_PI * n / 4);
      c += v * std::cos(2 * M_PI * n / 4);
    }
    double phase = std::atan2(s, c);
    const double expected = 2 * M_PI * (x % 19) / 19.0;
    double d = std::remainder(phase - expected, 2 * M_PI);
    EXPECT_LT(std::abs(d), 0.01) << "column " << x;
  }
}

TEST(Sequence, OptionsSayWhatIsWrong) {
  sl::SequenceOptions o;
  o.width = 1000;
  o.height = 700;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.phase_steps = 4;
  o.phase_period = 16;  // 1000 / 16 is not whole
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("does not divide"), std::string::npos) << why;
  EXPECT_EQ(error_kind_of([&] { sl::make_sequence(o); }), ErrorKind::usage);
  o.phase_period = 20;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.phase_steps = 2;
  EXPECT_FALSE(o.IsValid(&why));
  o.phase_steps = 0;
  o.gray_columns = o.gray_rows = false;
  EXPECT_FALSE(o.IsValid(&why));
}

TEST(Sequence, JsonRoundTripAndRefusals) {
  sl::SequenceOptions o;
  o.width = 640;
  o.height = 480;
  o.phase_steps = 5;
  o.phase_period = 32;
  o.phase_rows = true;
  const sl::PatternSequence seq = sl::make_sequence(o);
  const sl::PatternSequence back = sl::parse_sequence(sl::format_sequence(seq), "mem");
  EXPECT_EQ(back, seq);
  EXPECT_EQ(back.phase_row_period(), 32);
  EXPECT_FALSE(sl::parse_sequence_exposure(sl::format_sequence(seq), "mem").has_value());
  EXPECT_NE(sl::format_sequence(seq).find("\"version\": 1"), std::string::npos);

  // With the exposure the scanner set: version 2, the same frames, the exposure read back.
  sl::SequenceExposure exposure{41000, 0.846, 0.85, 0.99, 23017, 2, false};
  const std::string with_exposure = sl::format_sequence(seq, exposure);
  EXPECT_NE(with_exposure.find("\"version\": 2"), std::string::npos);
  EXPECT_EQ(sl::parse_sequence(with_exposure, "mem"), seq);
  const auto exposure_back = sl::parse_sequence_exposure(with_exposure, "mem");
  ASSERT_TRUE(exposure_back.has_value());
  EXPECT_EQ(*exposure_back, exposure);
  std::string no_exposure_time = with_exposure;
  no_exposure_time.replace(no_exposure_time.find("\"exposure_us\""), 13, "\"exposure_ms\"");
  EXPECT_EQ(error_kind_of([&] { sl::parse_sequence_exposure(no_exposure_time, "x"); }), ErrorKind::malformed);

  const std::string good = sl::format_sequence(sl::opencv_graycode_layout(64, 32));
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  EXPECT_EQ(error_kind_of([&] { sl::parse_sequence(replaced("\"version\": 1", "\"version\": 3"), "x"); }),
            ErrorKind::unsupported_version);
  // Version 2 is version 1 with the exposure the scanner set; it cannot come without one.
  EXPECT_EQ(error_kind_of([&] { sl::parse_sequence(replaced("\"version\": 1", "\"version\": 2"), "x"); }),
            ErrorKind::malformed);
  EXPECT_EQ(error_kind_of([&] { sl::parse_sequence(replaced("facecap-sl-sequence", "other"), "x"); }),
            ErrorKind::unsupported_version);
  EXPECT_EQ(error_kind_of([&] { sl::parse_sequence(good.substr(0, good.size() / 2), "x"); }), ErrorKind::malformed);
  EXPECT_EQ(error_kind_of([&] { sl::parse_sequence(replaced("\"bit\": 5", "\"bit\": 9"), "x"); }),
            ErrorKind::malformed);
  // Dropping one inverse leaves a bit plane that cannot be classified robustly.
  EXPECT_EQ(error_kind_of([&] { sl::parse_sequence(replaced("\"inverse\": true", "\"inverse\": false"), "x"); }),
            ErrorKind::malformed);
  EXPECT_EQ(error_kind_of([&] { sl::parse_sequence(replaced("\"white\"", "\"purple\""), "x"); }), ErrorKind::malformed);
  EXPECT_EQ(error_kind_of([&] { sl::parse_sequence("[]", "x"); }), ErrorKind::malformed);
}

TEST(ScanFrames, WriteReadRoundTripAndBadFolders) {
  facecap::test::ScratchDir dir("sl_scan_frames");
  const sl::PatternSequence seq = sl::opencv_graycode_layout(64, 32);
  std::vector<cv::Mat> frames;
  for (int i = 0; i < seq.size(); ++i) {
    cv::Mat f(24, 40, CV_16UC1, cv::Scalar(i * 1000));
    frames.push_back(f);
  }
  sl::write_scan_frames(dir / "scan", seq, frames);
  const sl::ScanFrames back = sl::read_scan_frames(dir / "scan");
  EXPECT_EQ(back.sequence, seq);
  ASSERT_EQ(back.images.size(), frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) EXPECT_EQ(cv::norm(back.images[i], frames[i], cv::NORM_INF), 0.0);

  EXPECT_EQ(error_kind_of([&] { sl::read_scan_frames(dir / "scan", cv::Size(64, 31)); }), ErrorKind::inconsistent);
  EXPECT_EQ(error_kind_of([&] { sl::read_scan_frames(dir / "nothing"); }), ErrorKind::file_not_found);

  // A bare folder (OpenCV layout) needs the projector size and the right number of frames.
  for (int i = 0; i < seq.size(); ++i)
    cv::imwrite((dir / "bare" / ("f_" + std::to_string(100 + i) + ".png")).string(),
                (facecap::ensure_directory(dir / "bare"), frames[static_cast<std::size_t>(i)]));
  EXPECT_EQ(error_kind_of([&] { sl::read_scan_frames(dir / "bare"); }), ErrorKind::usage);
  EXPECT_EQ(sl::read_scan_frames(dir / "bare", cv::Size(64, 32)).images.size(), frames.size());
  EXPECT_EQ(error_kind_of([&] { sl::read_scan_frames(dir / "bare", cv::Size(64, 64)); }), ErrorKind::inconsistent);

  // Different sizes, a missing frame, a truncated PNG.
  cv::imwrite((dir / "scan" / "frames" / "003.png").string(), cv::Mat(24, 41, CV_16UC1, cv::Scalar(0)));
  EXPECT_EQ(error_kind_of([&] { sl::read_scan_frames(dir / "scan"); }), ErrorKind::inconsistent);
  std::filesystem::remove(dir / "scan" / "frames" / "003.png");
  EXPECT_EQ(error_kind_of([&] { sl::read_scan_frames(dir / "scan"); }), ErrorKind::inconsistent);
  const std::string png = facecap::read_file(dir / "scan" / "frames" / "004.png");
  facecap::write_file_atomic(dir / "scan" / "frames" / "003.png", png.substr(0, png.size() / 2));
  EXPECT_EQ(error_kind_of([&] { sl::read_scan_frames(dir / "scan"); }), ErrorKind::malformed);
}
