// The checks that camera and rig calibration options share (their robust first pass and outlier
// rejection are the same), so both IsValid()s say the same thing in the same words.
#pragma once
#include <string>

namespace facecap::calib::detail {

// Why the robust-loss, outlier and iteration settings are invalid, or "" when they are fine.
inline std::string robust_solve_problem(double huber_px, double outlier_sigmas, double min_outlier_px,
                                        int max_iterations) {
  if (!(huber_px > 0)) return "huber_px must be positive";
  if (!(outlier_sigmas >= 2)) return "outlier_sigmas must be at least 2";
  if (!(min_outlier_px > 0)) return "min_outlier_px must be positive";
  if (max_iterations < 1) return "max_iterations must be at least 1";
  return "";
}

}  // namespace facecap::calib::detail
