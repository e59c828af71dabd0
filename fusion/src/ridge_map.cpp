#include "facecap/fusion/ridge_map.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "facecap/core/error.h"

namespace facecap::fusion {
namespace {

struct Hessian {
  cv::Mat xx, xy, yy, smooth;
};

Hessian hessian_at(const cv::Mat& image, double sigma) {
  Hessian h;
  cv::GaussianBlur(image, h.smooth, cv::Size(), sigma, sigma, cv::BORDER_REPLICATE);
  cv::Sobel(h.smooth, h.xx, CV_32F, 2, 0, 3, 1, 0, cv::BORDER_REPLICATE);
  cv::Sobel(h.smooth, h.xy, CV_32F, 1, 1, 3, 0.25, 0, cv::BORDER_REPLICATE);
  cv::Sobel(h.smooth, h.yy, CV_32F, 0, 2, 3, 1, 0, cv::BORDER_REPLICATE);
  return h;
}

float sample(const cv::Mat& image, float x, float y) {
  const int xi = std::clamp(int(std::lround(x)), 0, image.cols - 1);
  const int yi = std::clamp(int(std::lround(y)), 0, image.rows - 1);
  return image.at<float>(yi, xi);
}

// The cross-line curvature of pure noise at one scale: most of a difference image is skin that did
// not change, so the robust spread (1.4826 x the median absolute deviation) of the curvature over
// the whole image is the noise's.
float noise_floor(const Hessian& h, float norm) {
  std::vector<float> across;
  across.reserve(h.xx.total());
  for (int y = 0; y < h.xx.rows; ++y)
    for (int x = 0; x < h.xx.cols; ++x) {
      const float a = h.xx.at<float>(y, x), b = h.xy.at<float>(y, x), c = h.yy.at<float>(y, x);
      across.push_back(norm * (0.5f * (a + c) + std::sqrt(0.25f * (a - c) * (a - c) + b * b)));
    }
  auto median = [](std::vector<float>& v) {
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  const float centre = median(across);
  for (float& v : across) v = std::abs(v - centre);
  return 1.4826f * median(across);
}

// One scale's line strength: sigma^2-normalised (so scales compare), the cross-line curvature less
// the along-line one's magnitude (a dark pit curves both ways and is no line), kept only where the
// centre is darker than both sides.
void add_scale(const Hessian& h, double sigma, const RidgeMapOptions& options, cv::Mat& strength, cv::Mat* direction) {
  const float norm = float(sigma * sigma);
  const float side_factor = float(options.side_distance_sigmas);
  const float floor = float(options.noise_floor_sigmas) * noise_floor(h, norm);
  const float side = float(side_factor * sigma);
  for (int y = 0; y < strength.rows; ++y) {
    for (int x = 0; x < strength.cols; ++x) {
      const float a = h.xx.at<float>(y, x), b = h.xy.at<float>(y, x), c = h.yy.at<float>(y, x);
      const float mean = 0.5f * (a + c);
      const float radius = std::sqrt(0.25f * (a - c) * (a - c) + b * b);
      const float across = mean + radius, along = mean - radius;
      const float value = norm * (across - std::abs(along)) - floor;
      if (value <= strength.at<float>(y, x)) continue;
      // The eigenvector of `across` is the line's normal.
      float nx = b, ny = across - a;
      if (std::abs(nx) + std::abs(ny) < 1e-12f) { nx = across - c; ny = b; }
      const float length = std::hypot(nx, ny);
      if (length < 1e-12f) continue;
      nx /= length;
      ny /= length;
      const float centre = h.smooth.at<float>(y, x);
      const float left = sample(h.smooth, x - side * nx, y - side * ny);
      const float right = sample(h.smooth, x + side * nx, y + side * ny);
      const float contrast = std::min(left, right) - centre;
      if (contrast < float(options.min_side_contrast) * value) continue;
      strength.at<float>(y, x) = value;
      if (direction) direction->at<cv::Vec2f>(y, x) = cv::Vec2f(-ny, nx);
    }
  }
}

}  // namespace

cv::Mat dark_line_strength(const cv::Mat& difference, const RidgeMapOptions& options, cv::Mat* direction) {
  if (difference.type() != CV_32FC1 || difference.empty())
    throw Error(ErrorKind::internal, "dark_line_strength", "the difference must be a non-empty CV_32FC1 image");
  if (options.sigmas_px.empty())
    throw Error(ErrorKind::usage, "ridge map", "give at least one scale");
  cv::Mat strength = cv::Mat::zeros(difference.size(), CV_32FC1);
  if (direction) *direction = cv::Mat::zeros(difference.size(), CV_32FC2);
  for (const double sigma : options.sigmas_px) {
    if (!(sigma > 0)) throw Error(ErrorKind::usage, "ridge map", "scales must be positive");
    add_scale(hessian_at(difference, sigma), sigma, options, strength, direction);
  }
  return strength;
}

cv::Mat luminance(const cv::Mat& texture) {
  cv::Mat grey;
  if (texture.channels() == 3)
    cv::cvtColor(texture, grey, cv::COLOR_BGR2GRAY);
  else
    grey = texture;
  cv::Mat out;
  grey.convertTo(out, CV_32F);
  return out;
}

}  // namespace facecap::fusion
