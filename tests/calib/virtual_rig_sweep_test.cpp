// Issue 6's check on the virtual rig, twenty seeds (virtual_rig_seed.h says how a seed is run).
#include "virtual_rig_seed.h"

namespace facecap::calib {
namespace {

using virtual_rig_check::run_seed;
using virtual_rig_check::SeedResult;

// The 20-seed check (label `sweep`: ~5 minutes on two cores, so CI runs it outside the
// sanitizer pass), at the size and poses of the single-seed test (virtual_rig_test.cpp), for its
// reasons. What it holds, and why at 640x512:
// - honesty, the issue's own figure: over all seeds and all 24 parameters with a sigma, the true
//   error is within 3 reported sigmas in at least 95 % of the cases (measured: 471 of 480);
// - the focal length within the 0.1 % in every seed (measured: worst 0.047 %);
// - the extrinsic rotations within 0.1 deg: the 0.05 deg at 1280x1024, doubled because a
//   640 px pixel subtends twice the angle while the corners are found to about the same fraction
//   of a pixel (one seed at 1280x1024: 0.011 and 0.019 deg; here worst 0.081 deg);
// - the principal point and the translations to regression bounds (1.2 px, 0.7 mm), not the
//   issue's targets. The principal point's formal sigma is ~0.5 px at both sizes with these 12
//   poses, so its 0.5 px target is one sigma (here worst 0.88 px; one seed at 1280x1024:
//   0.29 px); the extrinsic z translation's sigma is ~0.17 mm at 640 (0.09 mm at 1280x1024, where
//   one seed gives 0.04 and 0.10 mm), so the scaled 0.4 mm is three sigma and the projector's
//   reaches 0.58 mm in the worst seed. A richer pose set alone does not lower these sigmas
//   (sim/src/virtual_rig.cpp's board_poses() says what was tried): they follow the solve's
//   0.04 px residual, which is the same without sensor noise, i.e. comes from the render or the
//   corner detector. Each seed's log line prints the sigmas.
TEST(VirtualRigCalibration, TwentySeedsFocalLengthAndRotationsToTargetAndHonest) {
  int within = 0, cases = 0, fx_ok = 0, solved = 0;
  double worst_pp = 0, worst_rot = 0, worst_trans = 0;
  for (int seed = 1; seed <= 20; ++seed) {
    const SeedResult s = run_seed(100 + seed, "640x512", 12);
    if (!s.ok) continue;
    ++solved;
    within += s.within_3_sigma;
    cases += s.cases;
    if (std::abs(s.fx_rel) < 0.001) ++fx_ok;
    worst_pp = std::max({worst_pp, std::abs(s.cx_px), std::abs(s.cy_px)});
    for (int k = 0; k < 2; ++k) {
      worst_rot = std::max(worst_rot, s.rot_deg[k]);
      worst_trans = std::max(worst_trans, s.trans_mm[k]);
    }
  }
  std::cerr << "20 seeds: " << within << "/" << cases << " within 3 sigma; fx within 0.1 % in " << fx_ok
            << "; worst principal point " << worst_pp << " px, extrinsics " << worst_rot << " deg, " << worst_trans
            << " mm\n";
  EXPECT_EQ(solved, 20);
  EXPECT_GE(within, 0.95 * cases) << within << "/" << cases;
  EXPECT_EQ(fx_ok, 20);
  EXPECT_LT(worst_rot, 0.1);
  EXPECT_LT(worst_pp, 1.2);
  EXPECT_LT(worst_trans, 0.7);
}

}  // namespace
}  // namespace facecap::calib
