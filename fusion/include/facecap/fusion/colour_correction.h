#pragma once
// A take's colour correction against the neutral: per channel, a gain and an offset on the 8-bit
// levels, fitted on skin that does not move between takes (the forehead, the nose) so that the
// texture rules, which compare levels pixel by pixel (docs/formats.md, "Textures"), see untouched
// skin at the same levels in every texture. The fit is robust: texels that changed for a reason
// other than the light (a wrinkle, a shadow, a highlight) are rejected as outliers.

#include <array>
#include <string>

#include <opencv2/core.hpp>

namespace facecap::fusion {

struct ColourFitOptions {
  int iterations = 5;          // refits, each after rejecting the texels beyond reject_sigmas
  double reject_sigmas = 3.0;  // in robust standard deviations (1.4826 x the median absolute residual)
  int min_samples = 100;       // fewer usable texels than this: no fit, the identity
  int clip_low = 3;            // texels at or below this level or at or above clip_high in either
  int clip_high = 252;         // image are left out: clipping breaks the linear model
  bool IsValid(std::string* error) const;
};

struct ColourCorrection {
  // corrected level = gain * level + offset, per channel in the images' order (BGR for colour).
  std::array<double, 3> gain{1, 1, 1};
  std::array<double, 3> offset{0, 0, 0};
  bool fitted = false;  // false: too few texels, the identity is returned
  int samples = 0;      // texels the final fit used (in all channels)
  std::array<double, 3> rms_before{0, 0, 0};  // levels, against the reference on those texels
  std::array<double, 3> rms_after{0, 0, 0};
  std::string report() const;
};

// Fits the correction that maps `image`'s levels to `reference`'s on the texels where `mask` is
// non-zero. `image` and `reference` are CV_8UC3 of one size, `mask` CV_8U of that size. Throws
// facecap::Error (usage) for invalid options, (inconsistent) for images that do not match.
ColourCorrection fit_colour_correction(const cv::Mat& image, const cv::Mat& reference, const cv::Mat& mask,
                                       const ColourFitOptions& options = {});

// Applies `correction` to every pixel of `image` (CV_8UC3), rounding and saturating.
void apply_colour_correction(const ColourCorrection& correction, cv::Mat* image);

}  // namespace facecap::fusion
