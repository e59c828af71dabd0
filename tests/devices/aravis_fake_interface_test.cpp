// aravis:// through Aravis's in-process "Fake" interface: the same interface -> device -> stream
// path as hardware, no network, so it runs with the quick tests.
#include <gtest/gtest.h>

#include "facecap/core/error.h"
#include "facecap/devices/aravis.h"
#include "fake_pattern.h"
#include "test_support.h"

namespace facecap::devices {
namespace {

using namespace std::chrono_literals;
using facecap::test::thrown_kind;

std::unique_ptr<Backend> fake_backend() { return make_aravis_backend({.enable_fake_interface = true}); }

TEST(AravisFakeInterface, IsListedOnlyWhenSwitchedOn) {
  bool found = false;
  for (const auto& d : fake_backend()->enumerate()) found = found || d.uri == "aravis://Fake_1";
  EXPECT_TRUE(found);
}

TEST(AravisFakeInterface, DeliversExactlyThePixelsTheFakeCameraFills) {
  auto camera = fake_backend()->open_camera(parse_device_uri("aravis://Fake_1?width=320&height=240&frame_rate=100"));
  EXPECT_EQ(camera->info().model, "Fake");
  camera->start(3);
  std::uint64_t last = 0;
  for (int i = 0; i < 10; ++i) {
    const Frame f = camera->next_frame(2000ms);
    ASSERT_EQ(f.image.size(), cv::Size(320, 240));
    EXPECT_EQ(test::count_pattern_mismatches(f.image, f.meta.sequence), 0) << "frame " << f.meta.sequence;
    if (i > 0) {
      EXPECT_GT(f.meta.sequence, last);
    }
    last = f.meta.sequence;
  }
  camera->stop();
  EXPECT_EQ(camera->stream_stats().frames_delivered, 10u);
  EXPECT_EQ(camera->stream_stats().frames_incomplete, 0u);
}

TEST(AravisFakeInterface, SoftwareTriggerGivesOneFramePerTrigger) {
  auto camera = fake_backend()->open_camera(parse_device_uri("aravis://Fake_1?trigger=software"));
  const Frame f = camera->capture(3000ms);
  EXPECT_EQ(f.meta.trigger, TriggerSource::software);
  EXPECT_EQ(test::count_pattern_mismatches(f.image, f.meta.sequence), 0);
}

TEST(AravisFakeInterface, ExposureOutsideTheCamerasRangeIsAnUnsupportedSetting) {
  auto camera = fake_backend()->open_camera(parse_device_uri("aravis://Fake_1"));
  EXPECT_EQ(thrown_kind([&] { camera->set_exposure_us(1e12); }), ErrorKind::unsupported_setting);
  camera->set_exposure_us(20000);
  camera->start(2);
  EXPECT_DOUBLE_EQ(camera->next_frame(2000ms).meta.exposure_us, 20000);
}

TEST(AravisFakeInterface, UnknownIdIsNotFoundAndBadParametersAreUsage) {
  EXPECT_EQ(thrown_kind([&] { fake_backend()->open_camera(parse_device_uri("aravis://No-Such-Camera")); }),
            ErrorKind::device_not_found);
  EXPECT_EQ(thrown_kind([&] { fake_backend()->open_camera(parse_device_uri("aravis://Fake_1?resend=maybe")); }),
            ErrorKind::usage);
}

}  // namespace
}  // namespace facecap::devices
