#pragma once
// The robust spread of residuals that the camera and rig solvers reject outliers against
// (private to calib/).
#include <algorithm>
#include <vector>

namespace facecap::calib::detail {

// The middle value (the upper one of an even count), 0 for none.
inline double median(std::vector<double> values) {
  if (values.empty()) return 0;
  const auto middle = values.begin() + static_cast<long>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

// The residual length above which a corner is an outlier: `outlier_sigmas` sigma of the spread
// the residuals show, and never below `min_outlier_px`. For 2-D Gaussian residuals the median of
// |r| is 1.1774 sigma (Rayleigh distribution), so a few outliers barely move sigma.
inline double outlier_threshold(const std::vector<double>& residual_norms, double outlier_sigmas, double min_outlier_px) {
  const double sigma = median(residual_norms) / 1.1774;
  return std::max(min_outlier_px, outlier_sigmas * sigma);
}

}  // namespace facecap::calib::detail
