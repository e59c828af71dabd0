// Reading a raw scan folder on both cores: the same frames, in sequence order, as one by one, and on
// a bad frame in the middle the one-line error that names it.
#include <gtest/gtest.h>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "facecap/core/image_io.h"
#include "facecap/structured_light/scan_frames.h"
#include "test_support.h"

namespace sl = facecap::structured_light;
namespace fs = std::filesystem;

namespace {

// A 160x80 camera seeing a 128x64 projector's OpenCV-layout sequence (28 frames), with noise, so
// that every frame's PNG differs and takes some decoding.
std::vector<cv::Mat> write_scan(const fs::path& dir) {
  const sl::PatternSequence seq = sl::opencv_graycode_layout(128, 64);
  cv::RNG rng(7);
  std::vector<cv::Mat> frames;
  for (int i = 0; i < seq.size(); ++i) {
    cv::Mat seen, noise(80, 160, CV_8UC1);
    cv::resize(seq.render(i), seen, cv::Size(160, 80), 0, 0, cv::INTER_NEAREST);
    rng.fill(noise, cv::RNG::UNIFORM, 0, 40);
    frames.push_back(seen * 0.8 + noise);
  }
  sl::write_scan_frames(dir, seq, frames);
  return frames;
}

// Reads with OpenCV's pool at `threads` threads (1: one by one on this thread), then restores it.
sl::ScanFrames read_with_threads(const fs::path& dir, int threads, std::optional<cv::Size> projector = std::nullopt) {
  const int saved = cv::getNumThreads();
  cv::setNumThreads(threads);
  struct Restore {
    int n;
    ~Restore() { cv::setNumThreads(n); }
  } restore{saved};
  return sl::read_scan_frames(dir, projector);
}

void expect_same_frames(const sl::ScanFrames& a, const sl::ScanFrames& b) {
  EXPECT_EQ(a.sequence, b.sequence);
  ASSERT_EQ(a.files, b.files);
  ASSERT_EQ(a.images.size(), b.images.size());
  for (std::size_t i = 0; i < a.images.size(); ++i) {
    ASSERT_EQ(a.images[i].type(), b.images[i].type()) << a.files[i];
    ASSERT_EQ(a.images[i].size(), b.images[i].size()) << a.files[i];
    EXPECT_EQ(cv::norm(a.images[i], b.images[i], cv::NORM_INF), 0.0) << a.files[i];
  }
}

// The error read_scan_frames throws on two threads, checked to be one line.
facecap::Error read_error(const fs::path& dir) {
  try {
    read_with_threads(dir, 2);
  } catch (const facecap::Error& e) {
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    return e;
  }
  ADD_FAILURE() << dir << " read without an error";
  return facecap::Error(facecap::ErrorKind::internal, "no error", "");
}

void truncate_file(const fs::path& file) {
  const std::string bytes = facecap::read_file(file);
  facecap::write_file_atomic(file, bytes.substr(0, bytes.size() / 3));
}

}  // namespace

TEST(ScanFrames, TwoThreadsReadTheFramesOneThreadReads) {
  facecap::test::ScratchDir dir("sl_scan_frames_same");
  const std::vector<cv::Mat> written = write_scan(dir / "scan");
  const sl::ScanFrames serial = read_with_threads(dir / "scan", 1);
  const sl::ScanFrames parallel = read_with_threads(dir / "scan", 2);
  expect_same_frames(serial, parallel);
  // And both are what was written, in sequence order.
  ASSERT_EQ(parallel.images.size(), written.size());
  for (std::size_t i = 0; i < written.size(); ++i) {
    EXPECT_EQ(parallel.files[i].filename(), sl::scan_frame_name(static_cast<int>(i)));
    EXPECT_EQ(cv::norm(parallel.images[i], written[i], cv::NORM_INF), 0.0) << i;
  }
}

// The real capture (42 frames of 1280x1024, OpenCV's layout in file-name order).
TEST(ScanFrames, RealCaptureReadsAlikeOnTwoThreads) {
  FACECAP_SKIP_WITHOUT_SHARED_DATA("structured_light/procam-graycode/capture_0");
  const fs::path capture = facecap::test::shared_data() / "structured_light/procam-graycode/capture_0";
  const sl::ScanFrames serial = read_with_threads(capture, 1, cv::Size(1024, 768));
  const sl::ScanFrames parallel = read_with_threads(capture, 2, cv::Size(1024, 768));
  ASSERT_EQ(parallel.images.size(), 42u);
  expect_same_frames(serial, parallel);
}

TEST(ScanFrames, ABadFrameInTheMiddleIsNamed) {
  facecap::test::ScratchDir dir("sl_scan_frames_bad");
  write_scan(dir / "scan");
  const fs::path frames = dir / "scan" / "frames";
  // Not an image at all.
  const std::string good = facecap::read_file(frames / "013.png");
  facecap::write_file_atomic(frames / "013.png", std::string("not a PNG, only text"));
  facecap::Error e = read_error(dir / "scan");
  EXPECT_EQ(e.kind(), facecap::ErrorKind::malformed);
  EXPECT_EQ(fs::path(e.subject()).filename(), "013.png") << e.what();
  // A truncated one.
  facecap::write_file_atomic(frames / "013.png", good);
  truncate_file(frames / "014.png");
  e = read_error(dir / "scan");
  EXPECT_EQ(e.kind(), facecap::ErrorKind::malformed);
  EXPECT_EQ(fs::path(e.subject()).filename(), "014.png") << e.what();
  // A missing one.
  fs::remove(frames / "014.png");
  e = read_error(dir / "scan");
  EXPECT_EQ(e.kind(), facecap::ErrorKind::inconsistent);
  EXPECT_EQ(fs::path(e.subject()).filename(), "014.png") << e.what();
}

// Two bad frames: the earlier in the sequence is named every time, as a read in order would,
// whichever of the two threads fails first.
TEST(ScanFrames, TheFirstBadFrameInSequenceOrderIsNamed) {
  facecap::test::ScratchDir dir("sl_scan_frames_two_bad");
  write_scan(dir / "scan");
  const fs::path frames = dir / "scan" / "frames";
  truncate_file(frames / "020.png");
  truncate_file(frames / "005.png");
  for (int round = 0; round < 10; ++round) {
    const facecap::Error e = read_error(dir / "scan");
    EXPECT_EQ(fs::path(e.subject()).filename(), "005.png") << e.what();
  }
  // A frame of another size (checked once every frame is decoded) before a truncated one (which
  // fails while decoding): still the first problem in sequence order.
  facecap::write_file_atomic(frames / "005.png", facecap::read_file(frames / "006.png"));
  cv::Mat small(40, 160, CV_8UC1, cv::Scalar(9));
  facecap::write_image(frames / "011.png", small);
  const facecap::Error e = read_error(dir / "scan");
  EXPECT_EQ(e.kind(), facecap::ErrorKind::inconsistent);
  EXPECT_EQ(fs::path(e.subject()).filename(), "011.png") << e.what();
}
