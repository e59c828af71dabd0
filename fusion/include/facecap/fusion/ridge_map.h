#pragma once
// Dark lines in a difference of luminance: where a target's skin is darker than the neutral's along a
// narrow line (a wrinkle's furrow), across the line the difference has a valley, so the larger
// eigenvalue of its Hessian is large and positive while the one along the line stays small. The
// map is the scale-normalised line strength of the strongest of a few scales.

#include <vector>

#include <opencv2/core.hpp>

namespace facecap::fusion {

struct RidgeMapOptions {
  // Gaussian scales in pixels: about half a furrow's width, from a fine line to a fold, at the
  // texture size they are for.
  std::vector<double> sigmas_px = {1.0, 2.0, 4.0};
  // A line, not the side of a step: the centre must be darker than both sides (this many sigmas
  // away along the line's normal) by at least `min_side_contrast` of the valley's own response.
  double side_distance_sigmas = 2.0;
  double min_side_contrast = 0.1;
  // The strength is measured above the noise: each scale's response less this many times the
  // response's robust spread over the image (sensor noise of both textures, mostly).
  double noise_floor_sigmas = 4.0;
};

// `difference` CV_32FC1 (target minus neutral luminance, in levels). Returns CV_32FC1 line strength
// (levels, >= 0; 0 where there is no dark line) and, in `direction`, each pixel's line direction
// as a unit vector (CV_32FC2), for the pixels whose strength is > 0. Strength is in levels above the
// noise floor (options.noise_floor_sigmas).
cv::Mat dark_line_strength(const cv::Mat& difference, const RidgeMapOptions& options, cv::Mat* direction = nullptr);

// The encoded luminance (Rec. 601 weights) of an 8-bit BGR or grey texture, as CV_32FC1 levels: the
// texture rules compare encoded levels, so the wrinkles are found on the same values.
cv::Mat luminance(const cv::Mat& texture);

}  // namespace facecap::fusion
