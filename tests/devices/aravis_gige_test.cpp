// aravis:// against a real GigE Vision peer on 127.0.0.1: Aravis's arv-fake-gv-camera-0.8, started
// and stopped by each test (CTest RESOURCE_LOCK gige_loopback keeps them from running at once:
// they all need GVCP port 3956 on loopback).
#include <gtest/gtest.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>

#include "child_process.h"
#include "facecap/core/error.h"
#include "facecap/core/image_io.h"
#include "facecap/devices/aravis.h"
#include "fake_pattern.h"
#include "test_support.h"

namespace facecap::devices {
namespace {

using namespace std::chrono_literals;
using test::ChildProcess;

// A serial of our own, so that the device id cannot be confused with another fake camera.
std::string unique_serial() { return "FC" + std::to_string(::getpid() % 100000); }

bool listed(Backend& backend, const std::string& uri) {
  for (const auto& d : backend.enumerate())
    if (d.uri == uri) return true;
  return false;
}

class FakeGigE : public ::testing::Test {
 protected:
  void start_camera(const std::vector<std::string>& extra = {}) {
    const std::string program = FACECAP_ARV_FAKE_GV_CAMERA;
    if (program.empty() || program.find("NOTFOUND") != std::string::npos) {
      GTEST_SKIP() << "arv-fake-gv-camera-0.8 (aravis-tools) is not installed";
    }
    serial_ = unique_serial();
    std::vector<std::string> args{"-i", "127.0.0.1", "-s", serial_};
    args.insert(args.end(), extra.begin(), extra.end());
    camera_process_ = std::make_unique<ChildProcess>(program, args);
    uri_ = "aravis://Aravis-Fake-" + serial_;
    // Discovery answers as soon as the camera has bound its GVCP socket.
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    while (!listed(*backend_, uri_)) {
      ASSERT_LT(std::chrono::steady_clock::now(), deadline) << uri_ << " never appeared";
    }
  }
  void TearDown() override { camera_process_.reset(); }

  std::unique_ptr<Backend> backend_ = make_aravis_backend();
  std::unique_ptr<ChildProcess> camera_process_;
  std::string serial_;
  std::string uri_;
};

TEST_F(FakeGigE, IsListedWithItsUriByTheCommandToo) {
  start_camera();
  if (IsSkipped() || HasFatalFailure()) return;
  const auto r = test::run_facecap({"devices", "--json"}, 30);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  bool found = false;
  for (const auto& d : j.at("devices")) found = found || d.at("uri") == uri_;
  EXPECT_TRUE(found) << r.out;
}

TEST_F(FakeGigE, StreamsFramesOfTheRightSizeWithRisingSequenceAndExactPixels) {
  start_camera();
  if (IsSkipped() || HasFatalFailure()) return;
  auto camera = backend_->open_camera(parse_device_uri(uri_));
  const CameraInfo info = camera->info();
  EXPECT_EQ(info.vendor, "Aravis");
  EXPECT_EQ(info.serial, serial_);
  EXPECT_EQ(info.sensor_width, 2048);
  camera->start(4);
  std::uint64_t last = 0;
  // 30 frames at the fake's 25 Hz span its 16-bit block-id wrap (it starts near 65400).
  for (int i = 0; i < 30; ++i) {
    const Frame f = camera->next_frame(2000ms);
    ASSERT_EQ(f.image.cols, 512);
    ASSERT_EQ(f.image.rows, 512);
    ASSERT_EQ(f.image.type(), CV_8UC1);
    EXPECT_EQ(f.meta.pixel_format, PixelFormat::mono8);
    if (i > 0) {
      EXPECT_GT(f.meta.sequence, last);
    }
    last = f.meta.sequence;
    EXPECT_EQ(test::count_pattern_mismatches(f.image, f.meta.sequence), 0) << "frame " << f.meta.sequence;
    EXPECT_EQ(f.meta.clock_domain, uri_.substr(std::string("aravis://").size()).insert(0, "aravis:"));
    EXPECT_GT(f.meta.host_arrival_ns, 0);
  }
  camera->stop();
  const StreamStats s = camera->stream_stats();
  EXPECT_EQ(s.frames_delivered, 30u);
  EXPECT_EQ(s.image_copies, 30u);  // one copy per frame: device buffer -> cv::Mat
}

TEST_F(FakeGigE, WithFivePercentLostPacketsEveryDeliveredFrameIsCompleteAndLossesAreCounted) {
  start_camera({"-r", "50"});
  if (IsSkipped() || HasFatalFailure()) return;
  // The fake camera drops 5 % of its GVSP packets and does not answer resend requests, so only
  // frames that happened to lose nothing can complete: 8000-byte packets make a 512x512 frame
  // 33 packets, of which about one frame in six arrives whole.
  auto camera = backend_->open_camera(parse_device_uri(uri_ + "?packet_size=8000&frame_rate=50"));
  camera->start(8);
  for (int i = 0; i < 8; ++i) {
    const Frame f = camera->next_frame(10000ms);
    ASSERT_EQ(f.image.size(), cv::Size(512, 512));
    EXPECT_EQ(test::count_pattern_mismatches(f.image, f.meta.sequence), 0) << "frame " << f.meta.sequence;
  }
  const StreamStats s = camera->stream_stats();
  EXPECT_EQ(s.frames_delivered, 8u);
  EXPECT_GT(s.frames_incomplete, 0u);  // damaged frames were seen, counted, and not delivered
  EXPECT_GT(s.packets_missing, 0u);
  EXPECT_GT(s.resend_requests, 0u);    // resend is on by default; the fake just never answers
}

TEST_F(FakeGigE, WithoutResendDamagedFramesAreCountedAndNeverDelivered) {
  start_camera({"-r", "50"});
  if (IsSkipped() || HasFatalFailure()) return;
  // A 64x32 region is 2 packets: about one frame in ten loses one, so both kinds keep coming.
  auto camera = backend_->open_camera(parse_device_uri(uri_ + "?resend=off&width=64&height=32&frame_rate=100"));
  camera->start(8);
  int delivered = 0;
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while ((delivered < 20 || camera->stream_stats().frames_incomplete == 0) &&
         std::chrono::steady_clock::now() < deadline) {
    const Frame f = camera->next_frame(5000ms);
    ASSERT_EQ(f.image.size(), cv::Size(64, 32));
    EXPECT_EQ(test::count_pattern_mismatches(f.image, f.meta.sequence), 0) << "frame " << f.meta.sequence;
    ++delivered;
  }
  const StreamStats s = camera->stream_stats();
  EXPECT_GT(s.frames_incomplete, 0u);
  EXPECT_EQ(s.resend_requests, 0u);
  EXPECT_GE(s.frames_delivered, 20u);
}

TEST_F(FakeGigE, KillingTheCameraMidStreamIsDisconnectedWithinTheTimeout) {
  start_camera();
  if (IsSkipped() || HasFatalFailure()) return;
  auto camera = backend_->open_camera(parse_device_uri(uri_));
  camera->start(4);
  for (int i = 0; i < 3; ++i) camera->next_frame(2000ms);
  camera_process_->stop(SIGKILL);
  const auto t0 = std::chrono::steady_clock::now();
  try {
    for (;;) camera->next_frame(4000ms);  // frames already in flight may still come
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::disconnected) << e.what();
  }
  const auto waited = std::chrono::steady_clock::now() - t0;
  // Detection: no frame for the probe period (0.5 s), then 1 s without a register answer.
  EXPECT_LT(waited, 4000ms);
  const auto t1 = std::chrono::steady_clock::now();
  camera.reset();  // closing a dead camera must not hang either
  EXPECT_LT(std::chrono::steady_clock::now() - t1, 1000ms);
}

TEST_F(FakeGigE, SnapWritesTheFrameAndReportsItsMetadata) {
  start_camera();
  if (IsSkipped() || HasFatalFailure()) return;
  test::ScratchDir dir("snap");
  const auto r = test::run_facecap({"snap", "--camera", uri_, "--out", (dir / "still.png").string(), "--json"}, 30);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const cv::Mat image = read_image(dir / "still.png");
  ASSERT_EQ(image.size(), cv::Size(512, 512));
  EXPECT_EQ(j.at("width"), 512);
  EXPECT_EQ(test::count_pattern_mismatches(image, j.at("metadata").at("sequence").get<std::uint64_t>()), 0);
}

TEST_F(FakeGigE, SnapExitsFourWithDisconnectedWhenTheCameraDiesWhileWaiting) {
  start_camera();
  if (IsSkipped() || HasFatalFailure()) return;
  test::ScratchDir dir("snap-dead");
  // Waiting for a hardware trigger that never comes keeps the stream armed until the kill.
  test::ProcessResult r;
  const auto t0 = std::chrono::steady_clock::now();
  std::thread snap([&] {
    r = test::run_facecap({"snap", "--camera", uri_ + "?trigger=hardware", "--out", (dir / "x.png").string(),
                           "--timeout-ms", "8000"},
                          30);
  });
  std::this_thread::sleep_for(1500ms);
  camera_process_->stop(SIGKILL);
  snap.join();
  EXPECT_EQ(r.exit_code, 4);
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_NE(r.err.find("disconnected"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(uri_), std::string::npos) << r.err;
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 8000ms);
  EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));
}

TEST_F(FakeGigE, ACameraHeldByAnotherProcessIsBusy) {
  start_camera();
  if (IsSkipped() || HasFatalFailure()) return;
  auto holder = backend_->open_camera(parse_device_uri(uri_));  // takes GigE Vision control
  holder->start(2);
  test::ScratchDir dir("snap-busy");
  const auto r = test::run_facecap(
      {"snap", "--camera", uri_, "--out", (dir / "x.png").string(), "--timeout-ms", "2000", "--json"}, 30);
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out).at("error").at("kind"), "device_busy") << r.out;
  holder->next_frame(2000ms);  // the holder is not disturbed
}

TEST_F(FakeGigE, WrongUriExitsFourWithOneLine) {
  start_camera();
  if (IsSkipped() || HasFatalFailure()) return;
  test::ScratchDir dir("snap-wrong");
  const auto r = test::run_facecap({"snap", "--camera", "aravis://Aravis-Fake-NOSUCH", "--out",
                                    (dir / "x.png").string(), "--timeout-ms", "2000"},
                                   30);
  EXPECT_EQ(r.exit_code, 4);
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_NE(r.err.find("aravis://Aravis-Fake-NOSUCH"), std::string::npos);
  const auto unknown = test::run_facecap({"snap", "--camera", "nosuchbackend://x", "--out", (dir / "x.png").string()});
  EXPECT_EQ(unknown.exit_code, 4);
  EXPECT_EQ(unknown.err_lines().size(), 1u) << unknown.err;
}

}  // namespace
}  // namespace facecap::devices
