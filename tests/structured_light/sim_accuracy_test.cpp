// Accuracy of the whole range-finder pipeline on the virtual rig: `facecap sim scan` records a raw
// scan (noise on, 1280x1024) with the true depth beside it in ground_truth/, and `facecap scan`
// replays it through acquisition, decoding and triangulation with the true rig file. By default the
// simulator writes Gray code and white/black only (OpenCV's layout): the Gray-code-alone figure.
// With --phase-steps it adds N-step phase along columns and rows, through the projector's gamma
// (2.2, not compensated): the phase figures, with the range finder's own choice of 8 steps at a
// 16-pixel period (8 steps cancel the gamma's harmonics up to the 6th; see decode.h).
// The face (FacePhaseShifting) is checked against the range finder's coverage and RMS goals.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "facecap/core/image_io.h"
#include "facecap/core/rig.h"
#include "projector_sight.h"
#include "test_support.h"

namespace fs = std::filesystem;
using facecap::test::run_facecap;

namespace {

using Accuracy = facecap::test::DepthAccuracy;

Accuracy scan_and_compare(const std::string& target, const facecap::test::ScratchDir& dir, int phase_steps = 0) {
  const fs::path rec = dir / ("sim_" + target), out = dir / ("scan_" + target);
  std::vector<std::string> sim = {"sim", "scan", "--target", target, "--out", rec.string()};
  if (phase_steps > 0) sim.insert(sim.end(), {"--phase-steps", std::to_string(phase_steps), "--phase-period", "16"});
  auto r = run_facecap(sim, 400);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  r = run_facecap({"scan", "--rangefinder", "replay://" + rec.string(), "--rig", (rec / "ground_truth" / "rig.yaml").string(),
                   "--out", out.string()},
                  200);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  if (r.exit_code != 0) return {};
  const cv::Mat truth = facecap::read_image(rec / "ground_truth" / "depth.tiff");
  const cv::Mat depth = facecap::read_image(out / "depth.tiff");
  EXPECT_EQ(truth.size(), depth.size());
  if (truth.size() != depth.size()) return {};
  const cv::Mat seen = facecap::test::projector_lit(truth, facecap::read_rig_file(rec / "ground_truth" / "rig.yaml"));
  const Accuracy a = facecap::test::compare_depth(truth, depth, seen);
  std::cout << target << ": depth RMS " << a.rms_m * 1e3 << " mm on " << a.both << " of " << a.lit
            << " ground-truth pixels the projector lights (" << 100.0 * a.both / std::max(1L, a.lit) << " %)\n";
  return a;
}

}  // namespace

// Plane at 0.7 m, Gray code alone: the goal is at most 0.5 mm depth RMS.
TEST(SimAccuracy, PlaneGrayCodeAlone) {
  facecap::test::ScratchDir dir("sl_sim_plane");
  const Accuracy a = scan_and_compare("plane", dir);
  EXPECT_GT(a.lit, 100000);
  EXPECT_LT(a.rms_m, 0.5e-3);
  EXPECT_GT(a.both, 0.97 * a.lit);
}

// Plane at 0.7 m with phase: the goal is at most 0.15 mm depth RMS, and the plane, lit all
// over, must decode as fully as with Gray code alone.
TEST(SimAccuracy, PlanePhaseShifting) {
  facecap::test::ScratchDir dir("sl_sim_plane_phase");
  const Accuracy a = scan_and_compare("plane", dir, 8);
  EXPECT_GT(a.lit, 100000);
  EXPECT_LT(a.rms_m, 0.15e-3);
  EXPECT_GT(a.both, 0.97 * a.lit);
}

// The face at the range finder's settings (noise on, 1280x1024, 8-step phase at a 16-px period): the
// goals are at least 97 % of the surface that camera and projector both see to be decoded, and at
// most 0.3 mm depth RMS where both decode; both are asserted at the goals themselves. Measured
// (seed 1): 0.10 mm at 98.3 %, so a change to the subject, the simulator or the decoder has ~1.3
// points of coverage and 0.2 mm of RMS to lose before it fails. (The simulator's skin spread was
// an image-space blur until it was made to stay on its surface (sim/src/scene.cpp): it carried the
// lit jaw's code onto the neck below the jaw's silhouette and across the nose's, 0.34 mm then.)
// Without the triangulation's fringe-compression and surface-support tests the face measures
// 0.17 mm at 99.2 %; with the fringe test alone 0.12 mm at 99.0 %.
TEST(SimAccuracy, FacePhaseShifting) {
  facecap::test::ScratchDir dir("sl_sim_face_phase");
  const Accuracy a = scan_and_compare("face", dir, 8);
  EXPECT_GT(a.lit, 200000);
  EXPECT_GE(a.both, 0.97 * a.lit);
  EXPECT_LT(a.rms_m, 0.3e-3);
}
