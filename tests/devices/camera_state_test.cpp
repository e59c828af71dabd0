// The Camera base's state machine (camera.h): the same misuse is refused with the same kind by
// every backend, and the normal sequence still works. The backends are real ones: the virtual rig
// (sim://rig), a replay of a folder the test writes, and Aravis's in-process fake camera.
#include <gtest/gtest.h>

#include <functional>

#include "facecap/core/error.h"
#include "facecap/core/image_io.h"
#include "facecap/devices/aravis.h"
#include "facecap/devices/recording.h"
#include "facecap/sim/backend.h"
#include "accepting_camera.h"
#include "test_support.h"

namespace facecap::devices {
namespace {

using namespace std::chrono_literals;

// Runs `call` and returns the kind it threw; fails the test if it did not throw a facecap::Error.
ErrorKind kind_of(const std::function<void()>& call) {
  try {
    call();
  } catch (const Error& e) {
    return e.kind();
  }
  ADD_FAILURE() << "the call was accepted";
  return ErrorKind::check_failed;  // any kind but the one expected, so the caller's EXPECT fails too
}

struct Backends {
  Backends() : frames("camera_state") {
    sim::register_sim_backend();
    register_backend(make_replay_backend());
    register_backend(make_aravis_backend({.enable_fake_interface = true}));
    for (int i = 0; i < 3; ++i) {
      write_image(frames / ("frame" + std::to_string(i) + ".png"), cv::Mat(24, 32, CV_8UC1, cv::Scalar(40 * i)));
    }
  }
  test::ScratchDir frames;
};

Backends& backends() {
  static Backends once;
  return once;
}

class CameraState : public ::testing::TestWithParam<const char*> {
 protected:
  std::unique_ptr<Camera> open() {
    const std::string uri = GetParam();
    if (uri == "replay") return open_camera("replay://" + backends().frames.path().string() + "?loop=1");
    backends();
    return open_camera(uri);
  }
};

TEST_P(CameraState, CallsOutOfOrderAreInternalErrorsOnEveryBackend) {
  auto camera = open();
  EXPECT_EQ(kind_of([&] { camera->next_frame(1000ms); }), ErrorKind::internal);
  EXPECT_EQ(kind_of([&] { camera->trigger_software(); }), ErrorKind::internal);
  EXPECT_FALSE(camera->streaming());

  camera->start(2);
  EXPECT_EQ(kind_of([&] { camera->start(2); }), ErrorKind::internal);
  EXPECT_EQ(kind_of([&] { camera->capture(1000ms); }), ErrorKind::internal);
  EXPECT_TRUE(camera->streaming());  // refusing the misuse did not stop the stream
  EXPECT_FALSE(camera->next_frame(3000ms).image.empty());

  camera->stop();
  EXPECT_NO_THROW(camera->stop());  // stopping an idle camera does nothing
  EXPECT_EQ(kind_of([&] { camera->next_frame(1000ms); }), ErrorKind::internal);
}

TEST_P(CameraState, TheNormalSequenceWorksAgainAfterAStop) {
  auto camera = open();
  for (int round = 0; round < 2; ++round) {
    camera->start(2);
    for (int i = 0; i < 2; ++i) EXPECT_FALSE(camera->next_frame(3000ms).image.empty()) << "round " << round;
    camera->stop();
    EXPECT_FALSE(camera->streaming());
  }
  EXPECT_FALSE(camera->capture(3000ms).image.empty());
  EXPECT_FALSE(camera->streaming());  // capture() leaves the camera idle
}

INSTANTIATE_TEST_SUITE_P(Backends, CameraState,
                         ::testing::Values("sim://rig?size=64x48&target=plane", "replay", "aravis://Fake_1"),
                         [](const ::testing::TestParamInfo<const char*>& param_info) {
                           const std::string uri = param_info.param;
                           return uri.substr(0, uri.find(':'));
                         });

// A backend of the test's own, for what the real ones cannot be made to do on demand: a start that
// fails, and a setting the device cannot change while streaming.
class FragileCamera final : public test::AcceptingCamera {
 public:
  FragileCamera() { fix_while_streaming(CameraSetting::pixel_format); }
  CameraInfo info() const override { return {"test://fragile", "", "", "", 8, 8, {PixelFormat::mono8}}; }
  bool fail_next_start = false;
  int formats_set = 0;

 private:
  void set_pixel_format_device(PixelFormat) override { ++formats_set; }
  void start_device(int) override {
    if (fail_next_start) {
      fail_next_start = false;
      throw Error(ErrorKind::device_busy, "test://fragile", "cannot allocate buffers");
    }
  }
  Frame next_frame_device(std::chrono::milliseconds) override { return {cv::Mat(8, 8, CV_8UC1), {}}; }
};

TEST(CameraBase, AFailedStartLeavesTheCameraIdle) {
  FragileCamera camera;
  camera.fail_next_start = true;
  EXPECT_EQ(kind_of([&] { camera.start(2); }), ErrorKind::device_busy);
  EXPECT_FALSE(camera.streaming());
  EXPECT_EQ(kind_of([&] { camera.next_frame(10ms); }), ErrorKind::internal);
  camera.start(2);  // not refused as a second start
  EXPECT_TRUE(camera.streaming());
}

TEST(CameraBase, ASettingFixedWhileStreamingIsRefusedOnlyWhileStreaming) {
  FragileCamera camera;
  camera.set_pixel_format(PixelFormat::mono8);
  camera.start(2);
  EXPECT_EQ(kind_of([&] { camera.set_pixel_format(PixelFormat::mono8); }), ErrorKind::unsupported_setting);
  EXPECT_NO_THROW(camera.set_exposure_us(1000));  // not fixed, so still allowed
  camera.stop();
  camera.set_pixel_format(PixelFormat::mono8);
  EXPECT_EQ(camera.formats_set, 2);  // the refused change never reached the device
}

}  // namespace
}  // namespace facecap::devices
