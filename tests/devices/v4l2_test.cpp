// v4l2://: enumeration and errors everywhere; streaming only where a capture device exists.
#include <gtest/gtest.h>

#include "facecap/core/error.h"
#include "facecap/devices/v4l2.h"
#include "test_support.h"

namespace facecap::devices {
namespace {

using namespace std::chrono_literals;

TEST(V4l2, EnumeratesThisMachineWithoutErrorAndListsOnlyV4l2Uris) {
  const auto found = make_v4l2_backend()->enumerate();  // nothing here; whatever there is elsewhere
  for (const auto& d : found) EXPECT_EQ(d.uri.rfind("v4l2://", 0), 0u) << d.uri;
}

TEST(V4l2, SkipsNodesThatAreNotCaptureDevicesAndMissingFolders) {
  test::ScratchDir dir("v4l2-enum");
  test::write_text(dir / "video0", "not a device");
  std::filesystem::create_directories(dir / "by-id");
  std::filesystem::create_symlink(dir / "video0", dir / "by-id" / "usb-Fake_Cam-video-index0");
  EXPECT_TRUE(enumerate_v4l2(dir.path(), dir / "by-id").empty());
  EXPECT_TRUE(enumerate_v4l2(dir / "absent", dir / "absent").empty());
}

TEST(V4l2, OpeningWhatIsNotACaptureDeviceIsNotFound) {
  test::ScratchDir dir("v4l2-open");
  test::write_text(dir / "video0", "not a device");
  for (const std::string& id : {(dir / "video0").string(), (dir / "video9").string()}) {
    try {
      make_v4l2_backend()->open_camera(DeviceUri{"v4l2", id, {}});
      FAIL() << id;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::device_not_found) << e.what();
      EXPECT_NE(std::string(e.what()).find(id), std::string::npos);
    }
  }
}

TEST(V4l2, FourccNamesAreTheNegotiatedOnes) {
  EXPECT_EQ(v4l2_fourcc_name(PixelFormat::mono8), "GREY");
  EXPECT_EQ(v4l2_fourcc_name(PixelFormat::yuyv), "YUYV");
  EXPECT_EQ(v4l2_fourcc_name(PixelFormat::mjpeg), "MJPG");
  EXPECT_EQ(v4l2_fourcc_name(PixelFormat::rgb8), "RGB3");
  EXPECT_EQ(v4l2_fourcc_name(PixelFormat::bayer_rg8), "");
}

TEST(V4l2Hardware, CapturesAStillFromTheFirstDevice) {
  const auto found = make_v4l2_backend()->enumerate();
  if (found.empty()) GTEST_SKIP() << "no V4L2 capture device on this machine";
  auto camera = make_v4l2_backend()->open_camera(parse_device_uri(found.front().uri));
  const Frame f = camera->capture(5000ms);
  EXPECT_EQ(f.image.cols, camera->info().sensor_width);
  EXPECT_EQ(f.image.rows, camera->info().sensor_height);
  EXPECT_EQ(f.meta.clock_domain, "CLOCK_MONOTONIC");
}

}  // namespace
}  // namespace facecap::devices
