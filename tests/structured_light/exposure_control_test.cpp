// The scanner's exposure control (structured_light/exposure_control.h) on the darkest skin the
// virtual rig renders (Fitzpatrick VI, sim/skin_tone.h), live through sim://rig's devices: the
// range camera at the rig's own exposure, which suits the head scan's light skin, gets a fraction
// of the signal back from dark skin; set from white frames, it gets the most the face can give.
//
// One scene per executable (noise on, seed 1, the neutral face), scanned with the range finder's
// own profile (8-step phase at a 16-px period) and graded against the true depth on the pixels the
// projector lights (tests/support/projector_sight.h). The goals (docs/accuracy.md, "Range scans"):
// 0.3 mm depth RMS and 95 % of the lit face decoded. They hold at the range camera's 1280x1024
// (structured_light_exposure_full_test, label heavy: 0.066 mm and 98.5 % measured); at the 320x256
// CI affords, a camera pixel spans nearly a quarter of the phase period and the triangulation's
// fringe test drops 40 % of any face, light or dark, so there the dark face with control is held
// to the light face's own coverage at that size instead.
#include <gtest/gtest.h>

#include <iostream>
#include <memory>

#include "facecap/sim/skin_tone.h"
#include "facecap/sim/world.h"
#include "facecap/structured_light/exposure_control.h"
#include "facecap/structured_light/scanner.h"
#include "projector_sight.h"

namespace facecap {
namespace {

namespace sl = structured_light;

struct DarkScan {
  std::optional<sl::SequenceExposure> exposure;
  sl::ScanFrames frames;
  test::DepthAccuracy accuracy;
};

#ifdef FACECAP_EXPOSURE_FULL_SIZE
constexpr int kWidth = 1280, kHeight = 1024;
#else
constexpr int kWidth = 320, kHeight = 256;
#endif

sim::SimOptions rig_options(sim::SkinType skin) {
  sim::SimOptions o;
  o.rig.set_camera_size(kWidth, kHeight);
  o.skin = skin;
  return o;
}

// One scan of the face through a fresh world's devices (the same seed: the same frames).
DarkScan scan_face(sim::SkinType skin, bool control) {
  auto world = std::make_shared<sim::SimWorld>(std::make_unique<sim::VirtualRig>(rig_options(skin)), "sim://rig");
  sim::VirtualRig& rig = world->rig();
  const sim::Subject& subject = rig.subject();
  const sim::Surface surface = subject.surface(subject.face("neutral"), rig.head_pose(0, false));
  world->stage(surface);
  devices::RangeFinderDevices devices = sim::open_sim_range_finder(world);
  DarkScan out;
  const sl::ScannerProfile profile;
  if (control) out.exposure = sl::control_exposure(*devices.camera, *devices.projector, {});
  out.frames = sl::acquire_scan(*devices.camera, *devices.projector, profile);
  const sl::ProcessedScan processed = sl::process_scan(out.frames, rig.rig(), profile);
  const cv::Mat truth = rig.projected_scan(surface).true_depth();
  out.accuracy = test::compare_depth(truth, processed.range.depth, test::projector_lit(truth, rig.rig()));
  std::cout << "skin " << sim::skin_type_name(skin) << ", " << (control ? "exposure control" : "fixed exposure") << ": depth RMS " << out.accuracy.rms_m * 1e3 << " mm on "
            << 100 * out.accuracy.coverage() << " % of " << out.accuracy.lit << " lit face pixels";
  if (out.exposure)
    std::cout << "; exposure " << out.exposure->exposure_us << " us, bright end " << out.exposure->bright_level
              << " after " << out.exposure->white_frames << " white frames";
  std::cout << "\n";
  return out;
}

// One test, so that CTest's one process per test case renders the scene once: the checks below
// each say which claim they hold.
TEST(DarkSkinScan, ExposureControlMeetsTheGoalsWhereFixedExposureFails) {
  const DarkScan controlled = scan_face(6, true);
  const DarkScan fixed = scan_face(6, false);
  ASSERT_TRUE(controlled.exposure.has_value());

  // With its own exposure control the scanner meets the range finder's goals on the darkest skin:
  // the exposure lands within the control's tolerance of its target, the depth within 0.3 mm RMS,
  // coverage at least 95 % at full size, and at 320x256 within a point of the light face's there.
  const structured_light::ExposureControlOptions defaults;
  EXPECT_FALSE(controlled.exposure->at_limit);
  EXPECT_NEAR(controlled.exposure->bright_level, defaults.target_level, defaults.target_level * defaults.tolerance);
  EXPECT_GT(controlled.accuracy.lit, kWidth * kHeight / 6);
  EXPECT_LT(controlled.accuracy.rms_m, 0.3e-3);
#ifdef FACECAP_EXPOSURE_FULL_SIZE
  EXPECT_GE(controlled.accuracy.coverage(), 0.95);
#else
  const DarkScan light = scan_face(sim::kScanSkin, false);
  EXPECT_GE(controlled.accuracy.coverage(), light.accuracy.coverage() - 0.01);
#endif

  // At the rig's fixed exposure the same face loses a third of its coverage or more (measured:
  // 63 % at 1280x1024, 35 % at 320x256): the control is what makes the goals.
  EXPECT_GT(controlled.exposure->exposure_us, 3 * sim::kSimCameraExposureUs);
  EXPECT_LT(fixed.accuracy.coverage(), controlled.accuracy.coverage() - 0.15);

#ifndef FACECAP_EXPOSURE_FULL_SIZE
  // Same seed, same bytes: the control and the scan again on a fresh world.
  const DarkScan again = scan_face(6, true);
  ASSERT_TRUE(again.exposure.has_value());
  EXPECT_EQ(*again.exposure, *controlled.exposure);
  ASSERT_EQ(again.frames.images.size(), controlled.frames.images.size());
  for (std::size_t i = 0; i < again.frames.images.size(); ++i)
    EXPECT_EQ(cv::norm(again.frames.images[i], controlled.frames.images[i], cv::NORM_INF), 0) << "frame " << i;
#endif
}

}  // namespace
}  // namespace facecap
