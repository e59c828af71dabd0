// The projector is a true inverse camera: decoding the virtual range camera's Gray-code frames
// with devices/structured_light gives, at every decoded pixel, the projector pixel that the true
// rig says lights the true surface there.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "facecap/sim/recordings.h"
#include "facecap/sim/virtual_rig.h"
#include "facecap/structured_light/decode.h"
#include "projector_sight.h"

namespace facecap::sim {
namespace {

void check(ScanTarget target, double min_decoded_share, double max_p95_px) {
  SimOptions o;
  o.rig.set_camera_size(640, 512);
  VirtualRig vr(o);
  Surface surface;
  if (target == ScanTarget::plane) {
    surface = vr.plane_surface();
  } else {
    const Subject& s = vr.subject();
    surface = s.surface(s.face("neutral"), vr.head_pose(0, true));
  }
  cv::Mat depth;
  const auto frames = vr.scan(surface, 5, &depth);
  const auto decoded = structured_light::decode(vr.sequence(), frames);
  const test::RangeProjectorSight sight(vr.rig());
  std::vector<double> col_err, row_err;
  int surface_pixels = 0;
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) {
      const auto lit = sight.at(u, v, depth.at<float>(v, u));
      if (!lit) continue;
      const Eigen::Vector2d& p = lit->pixel;
      ++surface_pixels;
      const float c = decoded.column.at<float>(v, u), r = decoded.row.at<float>(v, u);
      if (!std::isfinite(c) || !std::isfinite(r)) continue;
      col_err.push_back(std::abs(c - p.x()));
      row_err.push_back(std::abs(r - p.y()));
    }
  ASSERT_GT(surface_pixels, 1000);
  const double share = double(col_err.size()) / surface_pixels;
  std::sort(col_err.begin(), col_err.end());
  std::sort(row_err.begin(), row_err.end());
  const auto p95 = [](const std::vector<double>& e) { return e[e.size() * 95 / 100]; };
  std::printf("decoded %.1f%% of lit surface pixels; column error median %.2f, 95%% %.2f px; row 95%% %.2f px\n",
              100 * share, col_err[col_err.size() / 2], p95(col_err), p95(row_err));
  EXPECT_GT(share, min_decoded_share);
  // Gray code decodes the integer projector pixel: the true coordinate lies within half a pixel of
  // it, plus blur and noise at stripe edges. A wrong projector model (pose, distortion, pixel
  // centres) would put most pixels several pixels off.
  EXPECT_LT(p95(col_err), max_p95_px);
  EXPECT_LT(p95(row_err), max_p95_px);
}

// Measured: 98 % decoded, 95 % within 0.48 px.
TEST(SimDecode, PlaneDecodesToTheTrueProjectorPixels) { check(ScanTarget::plane, 0.9, 0.75); }
// On skin the finest stripes (0.35 mm) drown in the subsurface spread, so the decoder rejects more
// pixels (grazing cheeks, shadowed nose sides too) and errs more at stripe edges. Measured: 86 %
// decoded, 95 % within 0.89 px (54 % and 1.45 px while the simulator's spread was an image-space
// blur that also carried light across silhouettes).
TEST(SimDecode, FaceDecodesToTheTrueProjectorPixels) { check(ScanTarget::face, 0.75, 1.25); }

}  // namespace
}  // namespace facecap::sim
