// facecap decode end to end: a good raw scan folder, and each kind of bad input exits 3 with one line.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "facecap/core/file_io.h"
#include "facecap/core/image_io.h"
#include "facecap/structured_light/scan_frames.h"
#include "test_support.h"

namespace sl = facecap::structured_light;
namespace fs = std::filesystem;
using facecap::test::run_facecap;

namespace {

// A 160x120 camera that sees the 128x64 projector stretched by 0.75 (a known map), no noise.
void write_scan(const fs::path& dir) {
  const sl::PatternSequence seq = sl::opencv_graycode_layout(128, 64);
  std::vector<cv::Mat> frames;
  for (int i = 0; i < seq.size(); ++i) {
    cv::Mat seen;
    cv::resize(seq.render(i), seen, cv::Size(160, 80), 0, 0, cv::INTER_NEAREST);
    frames.push_back(seen);
  }
  sl::write_scan_frames(dir, seq, frames);
}

void expect_one_line_exit3(const facecap::test::ProcessResult& r, const std::string& names) {
  EXPECT_EQ(r.exit_code, 3) << r.err;
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_NE(r.err.find(names), std::string::npos) << r.err;
}

}  // namespace

TEST(DecodeCli, DecodesARawScanFolder) {
  facecap::test::ScratchDir dir("sl_decode_cli_good");
  write_scan(dir / "scan");
  const auto r = run_facecap({"--json", "decode", "--patterns", (dir / "scan").string(), "--out", (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const cv::Mat col = facecap::read_image(dir / "out" / "column.tiff");
  const cv::Mat row = facecap::read_image(dir / "out" / "row.tiff");
  const cv::Mat mask = facecap::read_image(dir / "out" / "mask.png");
  ASSERT_EQ(col.type(), CV_32FC1);
  ASSERT_EQ(col.size(), cv::Size(160, 80));
  // OpenCV's nearest-neighbour resize by 1.25: camera pixel u shows projector column floor(u * 0.8).
  long checked = 0;
  for (int v = 0; v < 80; ++v)
    for (int u = 0; u < 160; ++u) {
      ASSERT_EQ(mask.at<uchar>(v, u), 255) << u << "," << v;
      EXPECT_EQ(col.at<float>(v, u), std::floor(u * 0.8));
      EXPECT_EQ(row.at<float>(v, u), std::floor(v * 0.8));
      ++checked;
    }
  EXPECT_EQ(checked, 160 * 80);
  EXPECT_NE(r.out.find("\"decoded_pixels\": 12800"), std::string::npos) << r.out;
}

TEST(DecodeCli, BadInputExits3WithOneLine) {
  facecap::test::ScratchDir dir("sl_decode_cli_bad");
  const auto decode = [&](const fs::path& scan) {
    return run_facecap({"decode", "--patterns", scan.string(), "--out", (dir / "out").string()});
  };
  // Frames of different sizes.
  write_scan(dir / "sizes");
  facecap::write_image(dir / "sizes" / "frames" / "005.png", cv::Mat(81, 160, CV_8UC1, cv::Scalar(0)));
  expect_one_line_exit3(decode(dir / "sizes"), "005.png");
  // A missing frame.
  write_scan(dir / "missing");
  fs::remove(dir / "missing" / "frames" / "017.png");
  expect_one_line_exit3(decode(dir / "missing"), "017.png");
  // All-black frames.
  write_scan(dir / "black");
  for (int i = 0; i < 28; ++i)
    facecap::write_image(dir / "black" / "frames" / sl::scan_frame_name(i), cv::Mat(80, 160, CV_8UC1, cv::Scalar(0)));
  expect_one_line_exit3(decode(dir / "black"), "black");
  // A truncated PNG.
  write_scan(dir / "truncated");
  const fs::path f = dir / "truncated" / "frames" / "009.png";
  const std::string bytes = facecap::read_file(f);
  facecap::write_file_atomic(f, bytes.substr(0, bytes.size() / 3));
  expect_one_line_exit3(decode(dir / "truncated"), "009.png");
  // Nothing was written for any of them.
  EXPECT_FALSE(fs::exists(dir / "out" / "column.tiff"));
  // A bad --projector is usage (2), a folder without sequence.json and without --projector too.
  EXPECT_EQ(run_facecap({"decode", "--patterns", (dir / "sizes").string(), "--projector", "12x", "--out", "x"}).exit_code, 2);
  fs::remove(dir / "sizes" / "sequence.json");
  EXPECT_EQ(decode(dir / "sizes").exit_code, 2);
}

// The real capture through the command: the maps hold projector coordinates inside the projector.
TEST(DecodeCli, RealCaptureThroughTheCommand) {
  FACECAP_SKIP_WITHOUT_SHARED_DATA("structured_light/procam-graycode/capture_0");
  const fs::path capture = facecap::test::shared_data() / "structured_light/procam-graycode/capture_0";
  facecap::test::ScratchDir dir("sl_decode_cli_real");
  const auto r = run_facecap({"decode", "--patterns", capture.string(), "--projector", "1024x768", "--out",
                              (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const cv::Mat col = facecap::read_image(dir / "out" / "column.tiff");
  const cv::Mat mask = facecap::read_image(dir / "out" / "mask.png");
  ASSERT_EQ(col.size(), cv::Size(1280, 1024));
  double lo, hi;
  cv::minMaxLoc(col, &lo, &hi, nullptr, nullptr, mask);
  EXPECT_GE(lo, 0.0);
  EXPECT_LE(hi, 1023.0);
  EXPECT_GT(cv::countNonZero(mask), 1280 * 1024 / 2);  // the board and wall fill most of the view
  // NaN exactly where the mask is 0.
  long mismatched = 0;
  for (int v = 0; v < col.rows; ++v)
    for (int u = 0; u < col.cols; ++u) mismatched += std::isnan(col.at<float>(v, u)) == (mask.at<uchar>(v, u) != 0);
  EXPECT_EQ(mismatched, 0);
}
