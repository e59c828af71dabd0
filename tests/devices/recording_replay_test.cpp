// Recording any camera and playing it back through replay://: frame-exact, with the original
// metadata, deterministic, and without real-time waits unless asked.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "facecap/core/image_io.h"
#include "facecap/devices/recording.h"
#include "accepting_camera.h"
#include "test_support.h"

namespace facecap::devices {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

// A camera of the test's own: frames with noise images of three types and distinct metadata,
// 100 ms apart on the host clock.
class NoiseCamera final : public test::AcceptingCamera {
 public:
  CameraInfo info() const override {
    CameraInfo i;
    i.uri = "test://noise";
    i.vendor = "facecap tests";
    i.model = "noise";
    i.serial = "0001";
    i.sensor_width = 64;
    i.sensor_height = 48;
    i.pixel_formats = {PixelFormat::mono8, PixelFormat::mono16, PixelFormat::bgr8};
    return i;
  }

 private:
  Frame next_frame_device(std::chrono::milliseconds) override {
    static const int kTypes[] = {CV_8UC1, CV_16UC1, CV_8UC3};
    Frame f;
    f.image.create(48, 64, kTypes[n_ % 3]);
    cv::randu(f.image, 0, f.image.depth() == CV_16U ? 65535 : 255);
    f.meta.sequence = 1000 + 2 * n_;  // a gap, as a dropped frame would leave
    f.meta.device_timestamp_ns = 123456789012345 + n_ * 33'000'000;
    f.meta.clock_domain = "test:noise";
    f.meta.host_arrival_ns = 5'000'000'000 + n_ * 100'000'000;
    f.meta.exposure_us = 1000.5 + n_;
    f.meta.gain_db = 0.25 * n_;
    f.meta.trigger = TriggerSource::software;
    f.meta.pixel_format = n_ % 3 == 0 ? PixelFormat::mono8 : n_ % 3 == 1 ? PixelFormat::mono16 : PixelFormat::bgr8;
    f.meta.pattern_index = n_ - 1;
    ++n_;
    return f;
  }

  int n_ = 0;
};

void expect_same(const Frame& a, const Frame& b) {
  ASSERT_EQ(a.image.type(), b.image.type());
  ASSERT_EQ(a.image.size(), b.image.size());
  EXPECT_EQ(cv::norm(a.image, b.image, cv::NORM_INF), 0);
  EXPECT_EQ(to_json(a.meta), to_json(b.meta));
}

std::vector<Frame> record(const fs::path& dir, int count) {
  RecordingCamera camera(std::make_unique<NoiseCamera>(), dir);
  std::vector<Frame> frames;
  camera.start(2);
  for (int i = 0; i < count; ++i) frames.push_back(camera.next_frame(1s));
  camera.stop();
  EXPECT_EQ(camera.frames_recorded(), static_cast<std::size_t>(count));
  return frames;
}

std::unique_ptr<Camera> open_replay(const std::string& uri) { return make_replay_backend()->open_camera(parse_device_uri(uri)); }

TEST(RecordingReplay, PlaysBackEveryFrameAndItsMetadataExactlyAndTheSameEveryTime) {
  test::ScratchDir dir("rec");
  const auto original = record(dir.path(), 6);
  for (int run = 0; run < 2; ++run) {
    auto replay = open_replay("replay://" + dir.path().string());
    EXPECT_EQ(replay->info().model, "noise");
    EXPECT_EQ(replay->info().serial, "0001");
    replay->start(1);
    const auto t0 = std::chrono::steady_clock::now();
    for (const Frame& f : original) expect_same(replay->next_frame(1s), f);
    // Recorded 100 ms apart; played back without waiting (generous bound for a loaded machine).
    EXPECT_LT(std::chrono::steady_clock::now() - t0, 400ms);
    try {
      replay->next_frame(1s);
      FAIL() << "played past the end";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::timeout);
    }
  }
}

TEST(RecordingReplay, RealtimeKeepsTheRecordedPaceAndLoopStartsOver) {
  test::ScratchDir dir("rec-rt");
  const auto original = record(dir.path(), 4);
  auto replay = open_replay("replay://" + dir.path().string() + "?realtime=1&loop=1");
  replay->start(1);
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 4; ++i) replay->next_frame(1s);
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 300ms);  // three gaps of 100 ms
  expect_same(replay->next_frame(1s), original[0]);
}

TEST(RecordingReplay, SnapThroughTheCommandWritesTheFirstRecordedFrame) {
  test::ScratchDir dir("rec-snap");
  const auto original = record(dir / "rec", 2);
  const auto r = test::run_facecap(
      {"snap", "--camera", "replay://" + (dir / "rec").string(), "--out", (dir / "s.png").string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(cv::norm(read_image(dir / "s.png"), original[0].image, cv::NORM_INF), 0);
  EXPECT_EQ(nlohmann::json::parse(r.out).at("metadata").at("sequence"), 1000);
}

TEST(RecordingReplay, RefusesToOverwriteARecording) {
  test::ScratchDir dir("rec-twice");
  record(dir.path(), 1);
  try {
    RecordingWriter again(dir.path(), NoiseCamera().info());
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::io);
  }
}

TEST(RecordingReplay, BadRecordingsAreTypedErrors) {
  test::ScratchDir dir("rec-bad");
  record(dir.path(), 2);
  auto expect_kind = [](const std::string& uri, ErrorKind kind) {
    try {
      auto c = open_replay(uri);
      c->start(1);
      for (int i = 0; i < 3; ++i) c->next_frame(1s);
      ADD_FAILURE() << uri << " replayed";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), kind) << e.what();
    }
  };
  expect_kind("replay://" + (dir / "absent").string(), ErrorKind::device_not_found);
  const std::string manifest = read_file(dir / "recording.json");
  auto j = nlohmann::json::parse(manifest);
  j["version"] = 2;
  write_file_atomic(dir / "recording.json", j.dump());
  expect_kind("replay://" + dir.path().string(), ErrorKind::unsupported_version);
  write_file_atomic(dir / "recording.json", manifest);
  const std::string index = read_file(dir / "frames.jsonl");
  write_file_atomic(dir / "frames.jsonl", index.substr(0, index.size() / 2) + "\n");
  expect_kind("replay://" + dir.path().string(), ErrorKind::malformed);
  write_file_atomic(dir / "frames.jsonl", index);
  fs::remove(dir / "frames/000001.png");
  expect_kind("replay://" + dir.path().string(), ErrorKind::file_not_found);
}

TEST(RecordingReplay, PlaysAPlainFolderOfRealScanFramesInNameOrder) {
  FACECAP_SKIP_WITHOUT_SHARED_DATA("structured_light/procam-graycode/capture_0");
  const fs::path capture = test::shared_data() / "structured_light/procam-graycode/capture_0";
  auto replay = open_replay("replay://" + capture.string());
  replay->start(1);
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(capture)) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  ASSERT_EQ(files.size(), 42u);  // the README's full 42-frame sequence
  for (std::size_t i = 0; i < files.size(); i += 13) {
    while (true) {
      const Frame f = replay->next_frame(1s);
      if (f.meta.sequence != i) continue;
      EXPECT_EQ(f.meta.pattern_index, static_cast<int>(i));
      EXPECT_EQ(cv::norm(f.image, read_image(files[i]), cv::NORM_INF), 0) << files[i];
      break;
    }
  }
}

}  // namespace
}  // namespace facecap::devices
