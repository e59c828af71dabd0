// Issue 6's check on the virtual rig, one seed (virtual_rig_seed.h says how a seed is run).
#include "virtual_rig_seed.h"

namespace facecap::calib {
namespace {

using virtual_rig_check::run_seed;
using virtual_rig_check::SeedResult;

// One seed at 640x512 (the demo's size), 12 poses: ~30 s of CPU, most of it rendering.
//
// Tolerances, as in the 20-seed sweep (virtual_rig_sweep_test.cpp says why each is what it is at
// 640x512). Measured on this seed: photo fx 0.029 %, principal point (-0.60, +0.79) px, range
// camera 0.042 deg / 0.04 mm, projector 0.061 deg / 0.37 mm, 24 of 24 within 3 sigma.
// - fx to the 0.1 %, and the rotations to the 0.05 deg scaled to 640 px (0.1 deg);
// - the principal point (1.2 px) and the translations (0.7 mm) to regression bounds: with these
//   poses their formal sigmas (0.5 px; 0.17 mm along z) do not allow the 0.5 px and
//   0.2 mm. The bounds still catch the two simulator faults found behind the old 1.5 px cx bias
//   (an aliased board print: cx +1.5 px; a clipped range white frame: range camera 0.1 deg off)
//   and a flat-board solve of bent boards (fx 0.5 % low, principal points 4-8 px, 0.26 deg).
TEST(VirtualRigCalibration, BentBoardsAtDemoSizeRecoverTheRig) {
  const SeedResult s = run_seed(1, "640x512", 12);
  ASSERT_TRUE(s.ok);
  EXPECT_LT(std::abs(s.fx_rel), 0.001);
  EXPECT_LT(std::abs(s.cx_px), 1.2);
  EXPECT_LT(std::abs(s.cy_px), 1.2);
  for (int k = 0; k < 2; ++k) {
    EXPECT_LT(s.rot_deg[k], 0.1) << (k ? "projector" : "range camera");
    EXPECT_LT(s.trans_mm[k], 0.7) << (k ? "projector" : "range camera");
  }
  // 24 cases (4 intrinsics x 3 devices, 6 pose parameters x 2 devices); with honest sigmas
  // nearly all are within 3 sigma (99.7 % for Gaussian errors).
  EXPECT_GE(s.within_3_sigma, s.cases - 1) << s.within_3_sigma << "/" << s.cases;
}

}  // namespace
}  // namespace facecap::calib
