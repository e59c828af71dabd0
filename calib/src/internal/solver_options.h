// What the camera and rig solvers share about how they solve: the checks of their options (their
// robust first pass and outlier rejection are the same, so both IsValid()s say the same thing in
// the same words) and the Ceres settings both run with.
#pragma once
#include <ceres/ceres.h>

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

// Bundle-adjustment problems (poses eliminated by the Schur complement), solved to tolerances far
// below the corners' noise so that a converged solve is the least-squares optimum.
inline ceres::Solver::Options calibration_solver_options(int max_iterations) {
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::SPARSE_SCHUR;
  solver.max_num_iterations = max_iterations;
  solver.function_tolerance = 1e-12;
  solver.parameter_tolerance = 1e-12;
  solver.gradient_tolerance = 1e-14;
  solver.num_threads = 1;
  return solver;
}

// A solve whose result can be used: Ceres converged, rather than stopping at the iteration limit
// or failing.
inline bool converged(const ceres::Solver::Summary& summary) {
  return summary.IsSolutionUsable() && summary.termination_type == ceres::CONVERGENCE;
}

}  // namespace facecap::calib::detail
