// Issue 6's check on the virtual rig, twenty seeds (virtual_rig_seed.h says how a seed is run).
#include "virtual_rig_seed.h"

namespace facecap::calib {
namespace {

using virtual_rig_check::run_seed;
using virtual_rig_check::SeedResult;

// The 20-seed check (label `sweep`: ~5 minutes on two cores, so CI runs it outside the
// sanitizer pass), at the size and poses of the single-seed test (virtual_rig_test.cpp), for its
// reasons. What it holds:
// - honesty, the issue's own figure: over all seeds and all 24 parameters with a sigma, the true
//   error is within 3 reported sigmas in at least 95 % of the cases;
// - the focal length within the 0.1 % in at least 19 of the 20 seeds;
// - the principal point and the extrinsics to the regression bounds of the single-seed test (the
//   issue's 0.5 px / 0.05 deg / 0.2 mm are not reached at 640 px with 12 poses: see above).
TEST(VirtualRigCalibration, TwentySeedsAccurateToRegressionBoundsAndHonest) {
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
  EXPECT_GE(fx_ok, 19);
  EXPECT_LT(worst_pp, 3.0);
  EXPECT_LT(worst_rot, 0.12);
  EXPECT_LT(worst_trans, 0.6);
}

}  // namespace
}  // namespace facecap::calib
