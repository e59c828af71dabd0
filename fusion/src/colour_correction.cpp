#include "facecap/fusion/colour_correction.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "facecap/core/error.h"

namespace facecap::fusion {
namespace {

struct Sample {
  cv::Vec3b from, to;
};

// A least-squares line to = gain * from + offset over the kept samples of one channel.
void fit_line(const std::vector<Sample>& samples, const std::vector<bool>& kept, int c, double* gain, double* offset) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (!kept[i]) continue;
    const double x = samples[i].from[c], y = samples[i].to[c];
    n += 1, sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  const double det = n * sxx - sx * sx;
  // A channel of one level everywhere pins no gain: keep 1 and match the means.
  *gain = det > 1e-9 * n * n ? (n * sxy - sx * sy) / det : 1.0;
  *offset = n > 0 ? (sy - *gain * sx) / n : 0.0;
}

double residual(const Sample& s, int c, const ColourCorrection& k) { return s.to[c] - (k.gain[c] * s.from[c] + k.offset[c]); }

// Keeps the samples within reject_sigmas robust deviations in every channel.
std::vector<bool> inliers(const std::vector<Sample>& samples, const ColourCorrection& k, double reject_sigmas) {
  std::vector<bool> kept(samples.size(), true);
  for (int c = 0; c < 3; ++c) {
    std::vector<double> abs_res(samples.size());
    for (std::size_t i = 0; i < samples.size(); ++i) abs_res[i] = std::abs(residual(samples[i], c, k));
    std::vector<double> sorted = abs_res;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
    // At least half a level: 8-bit rounding alone leaves that much.
    const double sigma = std::max(1.4826 * sorted[sorted.size() / 2], 0.5);
    for (std::size_t i = 0; i < samples.size(); ++i)
      if (abs_res[i] > reject_sigmas * sigma) kept[i] = false;
  }
  return kept;
}

std::array<double, 3> rms(const std::vector<Sample>& samples, const std::vector<bool>& kept, const ColourCorrection& k) {
  std::array<double, 3> sum{0, 0, 0};
  double n = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (!kept[i]) continue;
    n += 1;
    for (int c = 0; c < 3; ++c) sum[c] += std::pow(residual(samples[i], c, k), 2);
  }
  for (double& s : sum) s = n > 0 ? std::sqrt(s / n) : 0.0;
  return sum;
}

std::vector<Sample> usable_samples(const cv::Mat& image, const cv::Mat& reference, const cv::Mat& mask, const ColourFitOptions& o) {
  std::vector<Sample> samples;
  auto unclipped = [&](const cv::Vec3b& p) {
    for (int c = 0; c < 3; ++c)
      if (p[c] <= o.clip_low || p[c] >= o.clip_high) return false;
    return true;
  };
  for (int y = 0; y < image.rows; ++y) {
    const auto* from = image.ptr<cv::Vec3b>(y);
    const auto* to = reference.ptr<cv::Vec3b>(y);
    const auto* m = mask.ptr<uchar>(y);
    for (int x = 0; x < image.cols; ++x)
      if (m[x] && unclipped(from[x]) && unclipped(to[x])) samples.push_back({from[x], to[x]});
  }
  return samples;
}

}  // namespace

bool ColourFitOptions::IsValid(std::string* error) const {
  std::string why;
  if (iterations < 1) why = "iterations must be at least 1";
  else if (!(reject_sigmas > 1)) why = "reject_sigmas must be above 1";
  else if (min_samples < 2) why = "min_samples must be at least 2";
  else if (clip_low < 0 || clip_high > 255 || clip_low >= clip_high) why = "clip_low and clip_high must satisfy 0 <= low < high <= 255";
  if (error) *error = why;
  return why.empty();
}

std::string ColourCorrection::report() const {
  std::ostringstream out;
  if (!fitted) return "colour correction: not fitted (too few texels of rigid, visible skin), identity";
  out << "colour correction on " << samples << " texels:";
  for (int c = 0; c < 3; ++c)
    out << " [" << c << "] x" << gain[c] << (offset[c] < 0 ? " - " : " + ") << std::abs(offset[c]) << " (rms " << rms_before[c]
        << " -> " << rms_after[c] << ")";
  return out.str();
}

ColourCorrection fit_colour_correction(const cv::Mat& image, const cv::Mat& reference, const cv::Mat& mask,
                                       const ColourFitOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(ErrorKind::usage, "colour fit options", why);
  if (image.type() != CV_8UC3 || reference.type() != CV_8UC3 || mask.type() != CV_8U || image.size() != reference.size() ||
      image.size() != mask.size())
    throw Error(ErrorKind::inconsistent, "colour correction", "needs two 8-bit colour images and an 8-bit mask of one size");
  const std::vector<Sample> samples = usable_samples(image, reference, mask, options);
  ColourCorrection k;
  if (static_cast<int>(samples.size()) < options.min_samples) return k;
  std::vector<bool> kept(samples.size(), true);
  for (int it = 0; it < options.iterations; ++it) {
    for (int c = 0; c < 3; ++c) fit_line(samples, kept, c, &k.gain[c], &k.offset[c]);
    kept = inliers(samples, k, options.reject_sigmas);
  }
  k.samples = static_cast<int>(std::count(kept.begin(), kept.end(), true));
  if (k.samples < options.min_samples) return ColourCorrection{};
  k.fitted = true;
  k.rms_after = rms(samples, kept, k);
  k.rms_before = rms(samples, kept, ColourCorrection{});
  return k;
}

void apply_colour_correction(const ColourCorrection& correction, cv::Mat* image) {
  if (image->type() != CV_8UC3) throw Error(ErrorKind::inconsistent, "colour correction", "applies to 8-bit colour images only");
  // One lookup table per channel: 256 levels in, the corrected level out.
  cv::Mat lut(1, 256, CV_8UC3);
  for (int level = 0; level < 256; ++level)
    for (int c = 0; c < 3; ++c)
      lut.at<cv::Vec3b>(0, level)[c] = cv::saturate_cast<uchar>(correction.gain[c] * level + correction.offset[c]);
  cv::LUT(*image, lut, *image);
}

}  // namespace facecap::fusion
