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

// Which camera pixels of the true depth map the projector lights: projected into the projector
// (true rig), inside its image, and not behind a nearer point of the surface there (a z-buffer at
// projector resolution, 3x3 splats, 3 mm tolerance). The ground truth covers every surface pixel the
// camera sees; only these can be decoded.
cv::Mat projector_sees(const cv::Mat& truth, const facecap::Rig& rig) {
  const facecap::test::RangeProjectorSight sight(rig);
  cv::Mat zbuf(sight.projector().height(), sight.projector().width(), CV_32FC1, cv::Scalar(1e9));
  cv::Mat pix(truth.size(), CV_32FC3, cv::Scalar(-1, -1, 0));
  for (int y = 0; y < truth.rows; ++y)
    for (int x = 0; x < truth.cols; ++x) {
      const auto lit = sight.at(x, y, truth.at<float>(y, x));
      if (!lit) continue;
      const Eigen::Vector3d& p = lit->point;
      const Eigen::Vector2d& q = lit->pixel;
      pix.at<cv::Vec3f>(y, x) = cv::Vec3f(float(q.x()), float(q.y()), float(p.z()));
      const int u = int(std::lround(q.x())), v = int(std::lround(q.y()));
      for (int dv = -1; dv <= 1; ++dv)
        for (int du = -1; du <= 1; ++du) {
          const int uu = u + du, vv = v + dv;
          if (uu < 0 || vv < 0 || uu >= zbuf.cols || vv >= zbuf.rows) continue;
          float& zb = zbuf.at<float>(vv, uu);
          zb = std::min(zb, float(p.z()));
        }
    }
  cv::Mat seen(truth.size(), CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < truth.rows; ++y)
    for (int x = 0; x < truth.cols; ++x) {
      const cv::Vec3f q = pix.at<cv::Vec3f>(y, x);
      if (q[0] < 0) continue;
      const int u = int(std::lround(q[0])), v = int(std::lround(q[1]));
      seen.at<uchar>(y, x) = q[2] <= zbuf.at<float>(v, u) + 0.003f ? 255 : 0;
    }
  return seen;
}

struct Accuracy {
  double rms_m = 0;
  long truth = 0, both = 0;
};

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
  Accuracy a;
  if (r.exit_code != 0) return a;
  const cv::Mat truth = facecap::read_image(rec / "ground_truth" / "depth.tiff");
  const cv::Mat depth = facecap::read_image(out / "depth.tiff");
  EXPECT_EQ(truth.size(), depth.size());
  const cv::Mat seen = projector_sees(truth, facecap::read_rig_file(rec / "ground_truth" / "rig.yaml"));
  double sum2 = 0;
  for (int y = 0; y < truth.rows; ++y)
    for (int x = 0; x < truth.cols; ++x) {
      const float t = truth.at<float>(y, x), d = depth.at<float>(y, x);
      if (std::isnan(t) || !seen.at<uchar>(y, x)) continue;
      ++a.truth;
      if (std::isnan(d)) continue;
      ++a.both;
      sum2 += double(d - t) * double(d - t);
    }
  a.rms_m = std::sqrt(sum2 / std::max(1L, a.both));
  std::cout << target << ": depth RMS " << a.rms_m * 1e3 << " mm on " << a.both << " of " << a.truth
            << " ground-truth pixels the projector lights (" << 100.0 * a.both / std::max(1L, a.truth) << " %)\n";
  return a;
}

}  // namespace

// Plane at 0.7 m, Gray code alone: the goal is at most 0.5 mm depth RMS.
TEST(SimAccuracy, PlaneGrayCodeAlone) {
  facecap::test::ScratchDir dir("sl_sim_plane");
  const Accuracy a = scan_and_compare("plane", dir);
  EXPECT_GT(a.truth, 100000);
  EXPECT_LT(a.rms_m, 0.5e-3);
  EXPECT_GT(a.both, 0.97 * a.truth);
}

// Plane at 0.7 m with phase: the goal is at most 0.15 mm depth RMS, and the plane, lit all
// over, must decode as fully as with Gray code alone.
TEST(SimAccuracy, PlanePhaseShifting) {
  facecap::test::ScratchDir dir("sl_sim_plane_phase");
  const Accuracy a = scan_and_compare("plane", dir, 8);
  EXPECT_GT(a.truth, 100000);
  EXPECT_LT(a.rms_m, 0.15e-3);
  EXPECT_GT(a.both, 0.97 * a.truth);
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
  EXPECT_GT(a.truth, 200000);
  EXPECT_GE(a.both, 0.97 * a.truth);
  EXPECT_LT(a.rms_m, 0.3e-3);
}
