// Synchronised acquisition with an in-test camera/projector pair (a test double: the camera's frame
// is the projector's current pattern warped by a homography), its failure modes, and replay of a
// recorded scan re-decoding identically.
#include <gtest/gtest.h>

#include <cstring>
#include <opencv2/imgproc.hpp>

#include "facecap/core/error.h"
#include "facecap/structured_light/acquire.h"
#include "facecap/structured_light/decode.h"
#include "facecap/structured_light/replay.h"
#include "accepting_camera.h"
#include "test_support.h"

namespace sl = facecap::structured_light;
namespace dv = facecap::devices;

namespace {

class TestProjector final : public dv::Projector {
 public:
  TestProjector(int w, int h) : w_(w), h_(h) {}
  dv::ProjectorInfo info() const override { return {"test://projector", "test double", w_, h_, {}}; }
  void show(const cv::Mat& pattern, int index) override {
    image_ = pattern.clone();
    index_ = index;
  }
  int current_pattern() const override { return index_; }
  void blank() override {
    index_ = -1;
    image_ = cv::Mat(h_, w_, CV_8UC1, cv::Scalar(0));
  }
  const cv::Mat& image() const { return image_; }

 private:
  int w_, h_;
  int index_ = -1;
  cv::Mat image_;
};

enum class Fault { none, late, duplicate, missing, timeout };

class TestCamera final : public facecap::test::AcceptingCamera {
 public:
  TestCamera(const TestProjector& p, cv::Size size, Fault fault, int fault_at)
      : projector_(p), size_(size), fault_(fault), fault_at_(fault_at) {
    // A mild perspective view of the projector's image.
    const std::vector<cv::Point2f> cam = {{0, 0}, {float(size.width), 0}, {float(size.width), float(size.height)}, {0, float(size.height)}};
    const std::vector<cv::Point2f> proj = {{3, 2}, {60, 4}, {61, 30}, {2, 29}};
    projector_from_camera_ = cv::getPerspectiveTransform(cam, proj);
  }
  dv::CameraInfo info() const override { return {"test://camera", "test", "double", "0", size_.width, size_.height, {}}; }

 private:
  void trigger_software_device() override {
    // The exposure happens now, lit by the projector's current pattern.
    cv::Mat seen;
    cv::warpPerspective(projector_.image(), seen, projector_from_camera_, size_, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP);
    exposures_.push_back({seen, projector_.current_pattern()});
  }
  dv::Frame next_frame_device(std::chrono::milliseconds) override {
    const int k = static_cast<int>(delivered_++);
    auto frame_of = [&](std::size_t e) {
      dv::Frame f;
      f.image = exposures_[e].first;
      f.meta.pattern_index = exposures_[e].second;
      f.meta.sequence = e;
      return f;
    };
    if (k == fault_at_) {
      switch (fault_) {
        case Fault::late: return frame_of(exposures_.size() - 3);       // an exposure from two patterns ago
        case Fault::duplicate: return frame_of(exposures_.size() - 2);  // same as the frame just delivered
        case Fault::missing: {
          dv::Frame f = frame_of(exposures_.size() - 1);
          f.meta.pattern_index += 1;  // the camera skipped one: its counter is ahead
          return f;
        }
        case Fault::timeout: throw facecap::Error(facecap::ErrorKind::timeout, "test://camera", "no frame in time");
        case Fault::none: break;
      }
    }
    return frame_of(exposures_.size() - 1);
  }

  const TestProjector& projector_;
  cv::Size size_;
  Fault fault_;
  int fault_at_;
  cv::Mat projector_from_camera_;
  std::vector<std::pair<cv::Mat, int>> exposures_;
  std::size_t delivered_ = 0;
};

bool same_floats(const cv::Mat& a, const cv::Mat& b) {  // bit-exact, NaN included
  return a.size() == b.size() && a.type() == b.type() && std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

}  // namespace

TEST(Acquire, CapturesEveryPatternInOrderAndDecodes) {
  TestProjector projector(64, 32);
  TestCamera camera(projector, cv::Size(160, 96), Fault::none, -1);
  const sl::PatternSequence seq = sl::opencv_graycode_layout(64, 32);
  const sl::ScanFrames scan = sl::acquire_sequence(camera, projector, seq);
  ASSERT_EQ(scan.images.size(), static_cast<std::size_t>(seq.size()));
  EXPECT_FALSE(camera.streaming());
  EXPECT_EQ(projector.current_pattern(), -1);  // left blank
  const sl::Decoded d = sl::decode(scan.sequence, scan.images);
  // The corners of the camera map to the projector points of the homography (within one pixel).
  EXPECT_NEAR(d.column.at<float>(1, 1), 3, 1.0);
  EXPECT_NEAR(d.row.at<float>(1, 1), 2, 1.0);
  EXPECT_NEAR(d.column.at<float>(94, 158), 61, 1.0);
  EXPECT_NEAR(d.row.at<float>(94, 158), 30, 1.0);
  EXPECT_GT(d.summary.decoded, 0.9 * 160 * 96);
}

TEST(Acquire, LateDuplicateMissingOrTimedOutFramesFailTheScan) {
  const sl::PatternSequence seq = sl::opencv_graycode_layout(64, 32);
  const std::vector<std::pair<Fault, std::string>> cases = {
      {Fault::late, "late"}, {Fault::duplicate, "duplicate"}, {Fault::missing, "missing"}, {Fault::timeout, "no frame"}};
  for (const auto& [fault, word] : cases) {
    TestProjector projector(64, 32);
    TestCamera camera(projector, cv::Size(80, 48), fault, 7);
    try {
      sl::acquire_sequence(camera, projector, seq);
      ADD_FAILURE() << word << ": the scan went through";
    } catch (const facecap::Error& e) {
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
      EXPECT_EQ(facecap::exit_code_for(e.kind()), 4) << e.what();
    }
    EXPECT_FALSE(camera.streaming()) << word;
    EXPECT_EQ(projector.current_pattern(), -1) << word;
  }
  TestProjector small(32, 32);
  TestCamera camera(small, cv::Size(80, 48), Fault::none, -1);
  EXPECT_EQ(facecap::test::thrown_kind([&] { sl::acquire_sequence(camera, small, seq); }),
            facecap::ErrorKind::inconsistent);  // projector size vs sequence
}

// A recorded scan replayed through acquisition gives the same frames, and so the same decode, bit
// for bit; the replay projector refuses a sequence other than the recorded one.
TEST(Acquire, ReplayedScanReDecodesIdentically) {
  TestProjector projector(64, 32);
  TestCamera camera(projector, cv::Size(160, 96), Fault::none, -1);
  sl::SequenceOptions o;
  o.width = 64;
  o.height = 32;
  o.phase_steps = 4;
  o.phase_period = 16;
  const sl::PatternSequence seq = sl::make_sequence(o);
  const sl::ScanFrames original = sl::acquire_sequence(camera, projector, seq);
  facecap::test::ScratchDir dir("sl_replay");
  sl::write_scan_frames(dir / "scan", original.sequence, original.images);

  ASSERT_TRUE(sl::is_scan_folder(dir / "scan"));
  auto devices = sl::open_scan_range_finder("replay://" + (dir / "scan").string());
  const sl::ScanFrames replayed = sl::acquire_sequence(*devices.camera, *devices.projector, seq);
  ASSERT_EQ(replayed.images.size(), original.images.size());
  for (std::size_t i = 0; i < original.images.size(); ++i)
    EXPECT_EQ(cv::norm(replayed.images[i], original.images[i], cv::NORM_INF), 0.0) << i;
  const sl::Decoded a = sl::decode(original.sequence, original.images);
  const sl::Decoded b = sl::decode(replayed.sequence, replayed.images);
  EXPECT_TRUE(same_floats(a.column, b.column));
  EXPECT_TRUE(same_floats(a.row, b.row));

  // Another sequence on the replay projector is refused (columns only: its frame 12 is white where
  // the recording has a row plane).
  auto again = sl::open_scan_replay(dir / "scan");
  sl::SequenceOptions columns_only;
  columns_only.width = 64;
  columns_only.height = 32;
  columns_only.gray_rows = false;
  EXPECT_EQ(facecap::test::thrown_kind(
                [&] { sl::acquire_sequence(*again.camera, *again.projector, sl::make_sequence(columns_only)); }),
            facecap::ErrorKind::inconsistent);
  EXPECT_EQ(facecap::test::thrown_kind([&] { sl::open_scan_range_finder("replay://" + (dir / "nothing").string()); }),
            facecap::ErrorKind::device_not_found);
}

// Hardware synchronisation: a pattern-sequence projector whose trigger output is wired into a
// camera in hardware-trigger mode. The camera double knows nothing of patterns (pattern_index -1):
// each pulse exposes the pattern the projector shows at that moment, and frames queue in order.
namespace {

enum class Pulse { once, missed, doubled };

class TriggeredCamera final : public facecap::test::AcceptingCamera {
 public:
  dv::CameraInfo info() const override { return {"test://hw-camera", "test", "double", "0", 64, 32, {}}; }
  // The trigger input: one exposure, only while streaming in hardware-trigger mode.
  void pulse(const cv::Mat& lit) {
    if (!streaming() || trigger != dv::TriggerSource::hardware) return;
    dv::Frame f;
    f.image = lit.clone();
    f.meta.sequence = counter_++;
    f.meta.trigger = dv::TriggerSource::hardware;
    queue_.push_back(f);
  }
  dv::TriggerSource trigger = dv::TriggerSource::software;

 private:
  void set_trigger_device(dv::TriggerSource t) override { trigger = t; }
  void stop_device() noexcept override { queue_.clear(); }
  void trigger_software_device() override { ADD_FAILURE() << "software trigger in a hardware-synchronised scan"; }
  dv::Frame next_frame_device(std::chrono::milliseconds) override {
    if (queue_.empty()) throw facecap::Error(facecap::ErrorKind::timeout, "test://hw-camera", "no frame in time");
    dv::Frame f = queue_.front();
    queue_.erase(queue_.begin());
    return f;
  }

  std::vector<dv::Frame> queue_;
  std::uint64_t counter_ = 100;  // a camera's counter need not start at 0
};

class TestSequenceProjector final : public sl::TriggeringProjector {
 public:
  TestSequenceProjector(TriggeredCamera& camera, Pulse pulse, int at) : camera_(camera), pulse_(pulse), at_(at) {}
  std::string uri() const override { return "test://sequence-projector"; }
  cv::Size size() const override { return {64, 32}; }
  void load(const sl::PatternSequence& s) override { sequence_ = s; }
  // Plays at once (the double has no clock): one pulse per pattern, or none / two at pattern `at`.
  void play() override {
    playing = true;
    for (int i = 0; i < sequence_.size(); ++i) {
      const cv::Mat lit = sequence_.render(i);
      if (i == at_ && pulse_ == Pulse::missed) continue;
      camera_.pulse(lit);
      if (i == at_ && pulse_ == Pulse::doubled) camera_.pulse(lit);
    }
  }
  void stop() override { playing = false; }
  bool playing = false;

 private:
  TriggeredCamera& camera_;
  Pulse pulse_;
  int at_;
  sl::PatternSequence sequence_;
};

}  // namespace

TEST(AcquireTriggered, FramesAreMatchedToPatternsByTriggerOrder) {
  TriggeredCamera camera;
  TestSequenceProjector projector(camera, Pulse::once, -1);
  const sl::PatternSequence seq = sl::opencv_graycode_layout(64, 32);
  const sl::ScanFrames scan = sl::acquire_sequence_triggered(camera, projector, seq);
  ASSERT_EQ(scan.images.size(), static_cast<std::size_t>(seq.size()));
  for (int i = 0; i < seq.size(); ++i)  // frame i shows pattern i, pixel for pixel
    EXPECT_EQ(cv::norm(scan.images[static_cast<std::size_t>(i)], seq.render(i), cv::NORM_INF), 0.0) << i;
  EXPECT_EQ(camera.trigger, dv::TriggerSource::hardware);
  EXPECT_FALSE(camera.streaming());
  EXPECT_FALSE(projector.playing);
  const sl::Decoded d = sl::decode(scan.sequence, scan.images);
  EXPECT_FLOAT_EQ(d.column.at<float>(5, 40), 40.0f);
  EXPECT_FLOAT_EQ(d.row.at<float>(5, 40), 5.0f);
}

TEST(AcquireTriggered, MissedOrDoubledTriggerFailsTheScan) {
  const sl::PatternSequence seq = sl::opencv_graycode_layout(64, 32);
  for (const auto& [pulse, word] : {std::pair{Pulse::missed, "missed trigger"}, std::pair{Pulse::doubled, "doubled trigger"}})
    for (int at : {0, 9, seq.size() - 1}) {
      TriggeredCamera camera;
      TestSequenceProjector projector(camera, pulse, at);
      try {
        sl::acquire_sequence_triggered(camera, projector, seq);
        ADD_FAILURE() << word << " at " << at << ": the scan went through";
      } catch (const facecap::Error& e) {
        EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
        EXPECT_EQ(facecap::exit_code_for(e.kind()), 4) << e.what();
      }
      EXPECT_FALSE(camera.streaming()) << word;
      EXPECT_FALSE(projector.playing) << word;
    }
}
