#include "facecap/core/image_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "test_support.h"

namespace facecap {
namespace {

using test::ScratchDir;

cv::Mat ramp(int type, int rows, int cols) {
  cv::Mat m(rows, cols, type);
  cv::randu(m, 0, CV_MAT_DEPTH(type) == CV_16U ? 65535 : 255);
  return m;
}

bool equal(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

TEST(ImageIo, PngRoundTripsEightAndSixteenBit) {
  ScratchDir dir("png");
  for (int type : {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1, CV_16UC3}) {
    const cv::Mat image = ramp(type, 37, 53);
    const auto path = dir / ("image" + std::to_string(type) + ".png");
    write_image(path, image);
    EXPECT_TRUE(equal(read_image(path), image)) << "type " << type;
  }
}

TEST(ImageIo, FloatTiffKeepsValuesAndNaN) {
  ScratchDir dir("tiff");
  cv::Mat depth(24, 32, CV_32FC1);
  cv::randu(depth, 0.4f, 0.9f);
  depth.at<float>(3, 5) = std::numeric_limits<float>::quiet_NaN();
  depth.at<float>(0, 0) = 1e-7f;
  write_image(dir / "depth.tiff", depth);
  const cv::Mat back = read_image(dir / "depth.tiff");
  ASSERT_EQ(back.type(), CV_32FC1);
  ASSERT_EQ(back.size(), depth.size());
  for (int r = 0; r < depth.rows; ++r)
    for (int c = 0; c < depth.cols; ++c) {
      const float a = depth.at<float>(r, c), b = back.at<float>(r, c);
      if (std::isnan(a)) EXPECT_TRUE(std::isnan(b));
      else EXPECT_EQ(a, b);
    }
}

TEST(ImageIo, TruncatedPngIsMalformed) {
  ScratchDir dir("truncated");
  write_image(dir / "full.png", ramp(CV_8UC1, 64, 64));
  std::string bytes = read_file(dir / "full.png");
  bytes.resize(bytes.size() / 2);
  write_file_atomic(dir / "half.png", bytes);
  try {
    read_image(dir / "half.png");
    FAIL() << "truncated PNG accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::malformed);
    EXPECT_NE(std::string(e.what()).find("half.png"), std::string::npos);
  }
}

TEST(ImageIo, MissingAndNonImageFilesAreNamed) {
  ScratchDir dir("bad");
  try {
    read_image(dir / "none.png");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::file_not_found);
  }
  test::write_text(dir / "text.png", "this is not a picture");
  try {
    read_image(dir / "text.png");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::malformed);
    EXPECT_NE(std::string(e.what()).find("text.png"), std::string::npos);
  }
}

TEST(ImageIo, RefusesTypesAFormatCannotHold) {
  ScratchDir dir("types");
  EXPECT_THROW(write_image(dir / "f.png", cv::Mat(4, 4, CV_32FC1, 0.5f)), Error);
  EXPECT_THROW(write_image(dir / "x.bmpx", cv::Mat(4, 4, CV_8UC1)), Error);
  EXPECT_FALSE(std::filesystem::exists(dir / "f.png"));
}

TEST(FileIo, AtomicWriteReplacesAndLeavesNoTemporaries) {
  ScratchDir dir("atomic");
  write_file_atomic(dir / "a.txt", "first");
  write_file_atomic(dir / "a.txt", "second");
  EXPECT_EQ(read_file(dir / "a.txt"), "second");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++entries;
  EXPECT_EQ(entries, 1);
}

TEST(FileIo, ReadRefusesFoldersAndOversizedFiles) {
  ScratchDir dir("limits");
  EXPECT_THROW(read_file(dir.path()), Error);
  write_file_atomic(dir / "big.txt", std::string(100, 'x'));
  try {
    read_file(dir / "big.txt", 10);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::malformed);
  }
}

TEST(FileIo, WriteIntoAnUnwritablePlaceIsAnIoError) {
  try {
    write_file_atomic("/proc/facecap-cannot-write-here/x.txt", "x");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::io);
    EXPECT_EQ(exit_code_for(e.kind()), 3);
  }
}

}  // namespace
}  // namespace facecap
