// sim://rig through the device interfaces, as snap, scan and capture use it.
#include <gtest/gtest.h>

#include "facecap/core/error.h"
#include "facecap/devices/backend.h"
#include "facecap/sim/backend.h"

namespace facecap::sim {
namespace {

class SimBackendTest : public ::testing::Test {
 protected:
  void SetUp() override { register_sim_backend(); }
};

TEST_F(SimBackendTest, CameraDeliversStillsOfTheRequestedSize) {
  auto camera = devices::open_camera("sim://rig?size=160x128&seed=3");
  EXPECT_EQ(camera->info().sensor_width, 160);
  const devices::Frame f = camera->capture(std::chrono::milliseconds(1000));
  ASSERT_EQ(f.image.type(), CV_8UC3);
  EXPECT_EQ(f.image.size(), cv::Size(160, 128));
  EXPECT_EQ(f.meta.clock_domain, "sim");
  // The face fills the middle: brighter than the dark backdrop in the corner.
  EXPECT_GT(cv::mean(f.image(cv::Rect(60, 44, 40, 40)))[1], cv::mean(f.image(cv::Rect(0, 0, 20, 20)))[1] + 20);
}

TEST_F(SimBackendTest, RangeFinderFramesShowThePatternTheProjectorLights) {
  auto rf = devices::open_range_finder("sim://rig?size=160x128&target=plane&noise=0");
  const auto p = rf.projector->info();
  ASSERT_EQ(p.width, 1024);
  rf.camera->start(2);
  rf.projector->show(cv::Mat(p.height, p.width, CV_8U, cv::Scalar(255)), 40);
  const devices::Frame white = rf.camera->next_frame(std::chrono::milliseconds(1000));
  rf.projector->blank();
  const devices::Frame black = rf.camera->next_frame(std::chrono::milliseconds(1000));
  rf.camera->stop();
  EXPECT_EQ(white.meta.pattern_index, 40);
  EXPECT_EQ(black.meta.pattern_index, -1);
  EXPECT_EQ(white.meta.sequence + 1, black.meta.sequence);
  const cv::Rect centre(60, 44, 40, 40);
  EXPECT_GT(cv::mean(white.image(centre))[0], 4 * cv::mean(black.image(centre))[0] + 20);
  // A pattern of the wrong size is refused, as a real projector's driver would.
  EXPECT_THROW(rf.projector->show(cv::Mat(10, 10, CV_8U), 0), Error);
}

TEST_F(SimBackendTest, BadUrisAreRefusedWithTheRightKind) {
  try {
    devices::open_camera("sim://other");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::device_not_found);
  }
  try {
    devices::open_camera("sim://rig?colour=7");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::usage);
  }
  try {
    auto c = devices::open_camera("sim://rig?size=160x128");
    c->set_trigger(devices::TriggerSource::software);
    c->start(1);
    c->next_frame(std::chrono::milliseconds(10));  // no trigger sent
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::timeout);
  }
}

}  // namespace
}  // namespace facecap::sim
