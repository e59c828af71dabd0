#pragma once
// Sub-pixel refinement of a checker corner by fitting a model of the blurred X-junction to the
// pixels around it (private to calib/).
//
// cv::cornerSubPix finds the point where the window's gradients are orthogonal to their offsets;
// it resamples the window at the current estimate by bilinear interpolation, which is not
// symmetric about a corner between pixel centres, so its answer depends on the corner's sub-pixel
// phase: 0.03-0.05 px RMS on ideal, noiseless renders of blurred corners (tests/sim/
// board_corner_truth_test.cpp). On the virtual rig that fixed-pattern error was the solve's
// whole 0.04 px residual, the same in every seed, and it moved the principal point by ~0.5 px.
// The fit evaluates its model at the pixel centres themselves (no resampling), so it has no
// such phase term: ~0.01 px on the same corners.
//
// Model: I(p) = a + b m + c m^2, m = erf(d1 / (sqrt2 s)) erf(d2 / (sqrt2 s)), with d1, d2 the
// signed distances of p from the two checker lines through the corner (angles t1, t2) and s the
// blur. The product of erfs is the Gaussian-blurred checker quadrant pattern; the c m^2 term
// absorbs a camera's non-linear response (gamma) to first order, so the fit needs no linear
// image. Levenberg-Marquardt over (corner, t1, t2, log s, a, b, c).

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace facecap::calib::detail {

struct SaddleFit {
  Eigen::Vector2d corner = Eigen::Vector2d::Zero();
  double blur_px = 0;
  double rms = 0;          // of the grey levels about the model
  double contrast = 0;     // |b|, grey levels
  bool ok = false;
};

// `grey`: 8-bit single channel. `guess`: the corner (facecap pixels); `line_angles`: the image
// directions (radians) of the board's two axes at the corner; `half`: the window's half size
// (the window must hold only this saddle). Not ok when the window leaves the image or the fit
// does not converge near the guess.
SaddleFit fit_saddle(const cv::Mat& grey, const Eigen::Vector2d& guess, double angle_1, double angle_2, int half);

}  // namespace facecap::calib::detail
