#pragma once
// The rigs the recorder tests record through: the virtual rig's devices (sim://rig), or a recorded
// folder played back through the replay backends, and the comparison of two recordings.

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "facecap/capture/photo_and_scan.h"
#include "facecap/core/error.h"
#include "facecap/core/image_io.h"
#include "facecap/devices/backend.h"
#include "facecap/devices/hardware.h"
#include "facecap/sim/backend.h"
#include "facecap/structured_light/replay.h"
#include "facecap/structured_light/scan_frames.h"

namespace facecap::capture::rigs {

struct RecorderRig {
  std::unique_ptr<devices::Camera> photo;
  devices::RangeFinderDevices range;
  RigDevices devices() const { return {photo.get(), range.camera.get(), range.projector.get()}; }
};

// Registers the backends the rigs below open.
class RecorderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    devices::register_hardware_backends();
    sim::register_sim_backend();
  }
};

inline RecorderRig open_sim_rig(const std::string& uri) { return {devices::open_camera(uri), devices::open_range_finder(uri)}; }

// A recorded folder as the replay backends open it: the photo as a plain folder of frames, the
// scan in `scan_folder` as a raw scan folder.
inline RecorderRig open_replay_rig(const std::filesystem::path& dir, const std::string& scan_folder) {
  return {devices::open_camera("replay://" + dir.string()),
          structured_light::open_scan_range_finder("replay://" + (dir / scan_folder).string())};
}

// OpenCV's 42-frame Gray-code layout for the rig's 1024x768 projector: a short sequence.
inline structured_light::PatternSequence small_sequence() { return structured_light::opencv_graycode_layout(1024, 768); }

inline void expect_same_pixels(const cv::Mat& a, const cv::Mat& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  ASSERT_EQ(a.type(), b.type()) << what;
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0) << what;
}

// The photo and every scan frame of two recorded folders hold the same pixels.
inline void expect_same_recording(const std::filesystem::path& a, const std::filesystem::path& b,
                                  const std::string& scan_folder) {
  expect_same_pixels(read_image(a / "photo.png"), read_image(b / "photo.png"), "photo");
  const structured_light::ScanFrames sa = structured_light::read_scan_frames(a / scan_folder);
  const structured_light::ScanFrames sb = structured_light::read_scan_frames(b / scan_folder);
  ASSERT_EQ(sa.images.size(), sb.images.size());
  for (std::size_t i = 0; i < sa.images.size(); ++i)
    expect_same_pixels(sa.images[i], sb.images[i], "frame " + std::to_string(i));
}

// Records what a recorder tells its hooks, and can fail before the scan. `committed` says whether
// the recorder's writer holds a capture: after_commit must find it there.
class LoggingHooks : public CaptureHooks {
 public:
  explicit LoggingHooks(std::function<bool(const std::string&)> committed) : committed_(std::move(committed)) {}
  std::vector<std::string> calls;
  bool fail_before_scan = false;
  void before_attempt(const std::string& name, int index, int attempt) override {
    calls.push_back("attempt " + name + " " + std::to_string(index) + " " + std::to_string(attempt));
  }
  void before_photo(const std::string& name, int index) override { calls.push_back("photo " + name + " " + std::to_string(index)); }
  void before_scan(const std::string& name, int index) override {
    calls.push_back("scan " + name + " " + std::to_string(index));
    if (fail_before_scan) throw Error(ErrorKind::disconnected, "test", "the range finder went away");
  }
  void after_commit(const std::string& name, int index, const std::filesystem::path& dir) override {
    calls.push_back("commit " + name + " " + std::to_string(index));
    EXPECT_TRUE(committed_(name)) << "after_commit runs once " << name << " is committed";
    EXPECT_TRUE(std::filesystem::exists(dir / "photo.png"));
  }

 private:
  std::function<bool(const std::string&)> committed_;
};

}  // namespace facecap::capture::rigs
