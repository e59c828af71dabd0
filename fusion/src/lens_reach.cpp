#include "lens_reach.h"

namespace facecap::fusion::internal {

double monotonic_radius_squared(const CameraModel& camera) {
  const auto& k = camera.params();
  constexpr double kStep = 1e-3, kMax = 3.0;
  for (double r = kStep; r < kMax; r += kStep) {
    const double r2 = r * r;
    const double slope = 1 + 3 * k[CameraModel::kK1] * r2 + 5 * k[CameraModel::kK2] * r2 * r2 + 7 * k[CameraModel::kK3] * r2 * r2 * r2;
    if (slope <= 0) return (r - kStep) * (r - kStep);
  }
  return kMax * kMax;
}

}  // namespace facecap::fusion::internal
