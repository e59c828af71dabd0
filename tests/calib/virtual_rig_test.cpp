// Issue 6's check on the virtual rig, one seed (virtual_rig_seed.h says how a seed is run).
#include "virtual_rig_seed.h"

namespace facecap::calib {
namespace {

using virtual_rig_check::run_seed;
using virtual_rig_check::SeedResult;

// One seed at 640x512 (the demo's size), 12 poses: ~30 s of CPU, most of it rendering.
//
// Tolerances. The focal length is held to the 0.1 % (measured: 0.004 %). The issue's
// other targets are not met yet (measured on this seed: photo cx 1.6 px off with sigma 0.8 px,
// range camera 0.066 deg / 0.23 mm, projector 0.066 deg / 0.25 mm; formal sigmas of the
// extrinsic z translation ~0.3 mm, so 12 poses at 640 px cannot reach 0.2 mm): the bounds here
// are regression bounds, tight enough to catch a flat-board solve of bent boards (which gave
// fx 0.5 % low, principal points 4-8 px and the range camera's rotation 0.26 deg off), and the
// honesty check asks each error to be within 3 of its own reported sigmas.
TEST(VirtualRigCalibration, BentBoardsAtDemoSizeRecoverTheRig) {
  const SeedResult s = run_seed(1, "640x512", 12);
  ASSERT_TRUE(s.ok);
  EXPECT_LT(std::abs(s.fx_rel), 0.001);
  EXPECT_LT(std::abs(s.cx_px), 3.0);
  EXPECT_LT(std::abs(s.cy_px), 3.0);
  for (int k = 0; k < 2; ++k) {
    EXPECT_LT(s.rot_deg[k], 0.12) << (k ? "projector" : "range camera");
    EXPECT_LT(s.trans_mm[k], 0.6) << (k ? "projector" : "range camera");
  }
  // 24 cases (4 intrinsics x 3 devices, 6 pose parameters x 2 devices); with honest sigmas
  // nearly all are within 3 sigma (99.7 % for Gaussian errors).
  EXPECT_GE(s.within_3_sigma, s.cases - 1) << s.within_3_sigma << "/" << s.cases;
}

}  // namespace
}  // namespace facecap::calib
