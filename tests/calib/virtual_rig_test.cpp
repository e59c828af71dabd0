// The calibration targets' check on the virtual rig, one seed (virtual_rig_seed.h says how a seed is run).
#include "virtual_rig_seed.h"

namespace facecap::calib {
namespace {

using virtual_rig_check::run_seed;
using virtual_rig_check::SeedResult;

// One seed at 640x512 (the demo's size), 12 poses: ~30 s of CPU, most of it rendering.
//
// Tolerances: the targets of docs/accuracy.md, as in the 20-seed sweep (virtual_rig_sweep_test.cpp).
// Measured on this seed: photo fx 0.009 %, principal point (-0.39, -0.08) px, range camera
// 0.013 deg / 0.06 mm, projector 0.016 deg / 0.03 mm, 24 of 24 within 3 sigma. They also catch
// the simulator and detector faults found behind earlier biases (an aliased board print: cx
// +1.5 px, and on boards square to the image 0.03 px per corner; cornerSubPix's phase error:
// principal point ~0.5 px; a clipped range white frame: range camera 0.1 deg off) and a
// flat-board solve of bent boards (fx 0.5 % low, principal points 4-8 px, 0.26 deg).
TEST(VirtualRigCalibration, BentBoardsAtDemoSizeRecoverTheRig) {
  const SeedResult s = run_seed(1, "640x512", 12);
  ASSERT_TRUE(s.ok);
  EXPECT_LT(std::abs(s.fx_rel), 0.001);
  EXPECT_LT(std::abs(s.cx_px), 0.5);
  EXPECT_LT(std::abs(s.cy_px), 0.5);
  for (int k = 0; k < 2; ++k) {
    EXPECT_LT(s.rot_deg[k], 0.05) << (k ? "projector" : "range camera");
    EXPECT_LT(s.trans_mm[k], 0.2) << (k ? "projector" : "range camera");
  }
  // 24 cases (4 intrinsics x 3 devices, 6 pose parameters x 2 devices); with honest sigmas
  // nearly all are within 3 sigma (99.7 % for Gaussian errors).
  EXPECT_GE(s.within_3_sigma, s.cases - 1) << s.within_3_sigma << "/" << s.cases;
}

}  // namespace
}  // namespace facecap::calib
