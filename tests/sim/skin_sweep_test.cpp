// The sweep over the virtual subject's skin tones (sim/skin_tone.h): for each Fitzpatrick type, the
// range finder's face depth accuracy and coverage with its own exposure control (live through
// sim://rig's devices, graded on the projector-lit face, as tests/structured_light/
// exposure_control_test.cpp), and the landmark detector's error on the neutral photo against the
// rig's true landmarks (as tests/fusion/landmark_rig_test.cpp). Label sweep: CI runs types I and VI
// at 320x256; FACECAP_SKIN_SWEEP=all runs the six, FACECAP_SKIN_SWEEP_SIZE=WxH another size (the
// table in docs/accuracy.md, "Skin tones of the virtual subject", is the six at 1280x1024).
//
// Bounds per tone: depth within the range finder's 0.3 mm RMS; at least 95 % of the lit face at
// 1280x1024 and more (at 320x256 the fringe test drops ~40 % of any face, light or dark: 50 %
// there); the landmarks within 300-W's failure threshold, 10 % of the outer-eye-corner distance.
#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>

#include "facecap/core/image_size.h"
#include "facecap/fusion/landmarks.h"
#include "facecap/sim/skin_tone.h"
#include "facecap/sim/world.h"
#include "facecap/structured_light/exposure_control.h"
#include "facecap/structured_light/scanner.h"
#include "landmark_measures.h"
#include "projector_sight.h"
#include "rig_shots.h"

namespace facecap {
namespace {

namespace sl = structured_light;

cv::Size sweep_size() {
  const char* size = std::getenv("FACECAP_SKIN_SWEEP_SIZE");
  return size ? parse_image_size(size, "FACECAP_SKIN_SWEEP_SIZE", 64, 4096) : cv::Size(320, 256);
}

std::vector<int> sweep_types() {
  const char* which = std::getenv("FACECAP_SKIN_SWEEP");
  if (which && std::string(which) == "all") return {1, 2, 3, 4, 5, 6};
  return {1, 6};
}

test::DepthAccuracy scan_with_exposure_control(sim::SkinType skin, cv::Size size, double* exposure_us) {
  sim::SimOptions o;
  o.rig.set_camera_size(size.width, size.height);
  o.skin = skin;
  auto world = std::make_shared<sim::SimWorld>(std::make_unique<sim::VirtualRig>(o), "sim://rig");
  sim::VirtualRig& rig = world->rig();
  const sim::Subject& subject = rig.subject();
  const sim::Surface surface = subject.surface(subject.face("neutral"), rig.head_pose(0, false));
  world->stage(surface);
  devices::RangeFinderDevices devices = sim::open_sim_range_finder(world);
  const sl::ScannerProfile profile;
  *exposure_us = sl::control_exposure(*devices.camera, *devices.projector, {}).exposure_us;
  const sl::ProcessedScan processed =
      sl::process_scan(sl::acquire_scan(*devices.camera, *devices.projector, profile), rig.rig(), profile);
  const cv::Mat truth = rig.projected_scan(surface).true_depth();
  return test::compare_depth(truth, processed.range.depth, test::projector_lit(truth, rig.rig()));
}

TEST(SimSkinSweep, RangeFinderAndLandmarksPerTone) {
  const cv::Size size = sweep_size();
  fusion::LandmarkDetector detector = fusion::LandmarkDetector::load_default();
  std::cout << "| type | exposure | depth RMS | lit face decoded | landmarks: mean / eye-corner distance | inner points, mm |\n";
  for (const int type : sweep_types()) {
    double exposure_us = 0;
    const test::DepthAccuracy depth = scan_with_exposure_control(type, size, &exposure_us);
    const test::RigShot shot = test::render_rig_shots(size.width, size.height, {"neutral"}, type).front();
    const fusion::FaceLandmarks found = detector.detect(shot.photo, "type " + sim::skin_type_name(type));
    const test::LandmarkErrors marks = test::landmark_errors(found.points, shot.truth, shot.visible);
    std::cout << "| " << sim::skin_type_name(type) << " | " << exposure_us / 1000 << " ms | " << depth.rms_m * 1e3
              << " mm | " << 100 * depth.coverage() << " % | " << 100 * marks.normalised << " % | "
              << marks.inner_mean_px * shot.mm_per_px << " |\n";
    EXPECT_LT(depth.rms_m, 0.3e-3) << "type " << type;
    EXPECT_GE(depth.coverage(), size.width >= 1280 ? 0.95 : 0.5) << "type " << type;
    EXPECT_LT(marks.normalised, 0.10) << "type " << type;
  }
}

}  // namespace
}  // namespace facecap
