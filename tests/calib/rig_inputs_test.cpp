// From captures to the joint solve's inputs (rig_inputs.h), and solved cameras into rig files
// (rig_update.h).
#include <gtest/gtest.h>

#include <cmath>

#include "facecap/calib/rig_inputs.h"
#include "facecap/calib/rig_update.h"
#include "facecap/core/error.h"
#include "test_support.h"

namespace facecap::calib {
namespace {

BoardObservation seen(int width, int height, int corners) {
  BoardObservation o;
  o.image_width = width;
  o.image_height = height;
  for (int i = 0; i < corners; ++i) {
    o.ids.push_back(i);
    o.pixels.emplace_back(10.0 + i, 20.0);
  }
  return o;
}

PoseObservations pose(int photo_width, int corners) {
  return {seen(photo_width, 1024, corners), seen(640, 512, corners + 1), seen(640, 512, corners + 2), 1024, 768};
}

Captures captures(int poses) {
  Captures c;
  for (int p = 0; p < poses; ++p) c.poses.push_back({"00" + std::to_string(p), {}, {}});
  return c;
}

TEST(StandardRigInputs, ThreeDevicesWithEveryPoseAndTheProjectorsOwnSize) {
  const auto devices = standard_rig_inputs(captures(2), {pose(1280, 10), pose(1280, 12)});
  ASSERT_EQ(devices.size(), 3u);
  EXPECT_EQ(devices[0].name, "photo");
  EXPECT_EQ(devices[1].name, "range_camera");
  EXPECT_EQ(devices[2].name, "range_projector");
  EXPECT_EQ(devices[0].kind, DeviceKind::camera);
  EXPECT_EQ(devices[2].kind, DeviceKind::projector);
  EXPECT_EQ(devices[0].width, 1280);
  EXPECT_EQ(devices[1].width, 640);
  EXPECT_EQ(devices[2].width, 1024);  // the sequence's projector, not the camera's image
  EXPECT_EQ(devices[2].height, 768);
  for (const auto& d : devices) {
    ASSERT_EQ(d.poses.size(), 2u) << d.name;
    EXPECT_TRUE(d.intrinsics.fixed[CameraModel::kK3]) << d.name;
  }
  EXPECT_EQ(devices[0].poses[1].size(), 12u);
  EXPECT_EQ(devices[2].poses[0].size(), 12u);
}

TEST(StandardRigInputs, APoseOfAnotherSizeIsInconsistentNamingIt) {
  try {
    standard_rig_inputs(captures(2), {pose(1280, 10), pose(1920, 10)});
    FAIL() << "a photo of another size was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::inconsistent);
    EXPECT_EQ(e.subject(), "001");
  }
}

TEST(RigUpdate, SetCameraReplacesItsDeviceAndKeepsTheOthers) {
  test::ScratchDir dir("rig_update");
  Rig rig = rig_to_update(dir / "none.yaml");
  EXPECT_TRUE(rig.devices.empty());
  rig.devices.push_back({});
  rig.devices.back().name = "range_camera";
  CameraCalibrationSummary solved;
  solved.model = CameraModel(640, 480, {500, 500, 319.5, 239.5, 0, 0, 0, 0, 0});
  solved.stddev.fill(0.5);
  solved.rms_px = 0.2;
  set_camera(rig, "photo", solved);
  ASSERT_EQ(rig.devices.size(), 2u);
  solved.stddev[0] = std::numeric_limits<double>::infinity();  // fx undetermined
  const RigDevice& photo = set_camera(rig, "photo", solved);
  ASSERT_EQ(rig.devices.size(), 2u);
  EXPECT_EQ(photo.name, "photo");
  EXPECT_FALSE(photo.params_stddev.has_value());  // a rig file holds only finite figures
  EXPECT_DOUBLE_EQ(*photo.rms_reprojection_px, 0.2);
  EXPECT_EQ(rig.devices[0].name, "range_camera");
  stamp_provenance(rig, "a test");
  EXPECT_EQ(rig.provenance["solved_by"], "a test");
  EXPECT_EQ(rig.provenance["solved_at"].size(), 20u);  // 2026-01-02T03:04:05Z
}

TEST(RigUpdate, UndeterminedSigmasAreDropped) {
  Rig rig;
  rig.devices.resize(2);
  rig.devices[0].pose_stddev = std::array<double, 6>{0, 0, 0, NAN, 0, 0};
  rig.devices[1].pose_stddev = std::array<double, 6>{1, 1, 1, 1, 1, 1};
  drop_undetermined_sigmas(rig);
  EXPECT_FALSE(rig.devices[0].pose_stddev.has_value());
  EXPECT_TRUE(rig.devices[1].pose_stddev.has_value());
}

}  // namespace
}  // namespace facecap::calib
