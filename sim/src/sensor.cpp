#include "facecap/sim/sensor.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core/utility.hpp>

#include "facecap/core/error.h"

namespace facecap::sim {

bool SensorOptions::IsValid(std::string* error) const {
  std::string why;
  if (!(full_well_e >= 10 && full_well_e <= 1e7)) why = "full well must be 10..1e7 electrons";
  else if (!(read_noise_e >= 0 && read_noise_e < full_well_e)) why = "read noise must be 0..full well";
  else if (!(response_gamma >= 0.2 && response_gamma <= 5)) why = "response gamma must be 0.2..5";
  else if (bit_depth != 8 && bit_depth != 16) why = "bit depth must be 8 or 16";
  if (error) *error = why;
  return why.empty();
}

std::uint64_t mix_seed(std::uint64_t a, std::uint64_t b) {
  std::uint64_t z = a * 0x9E3779B97F4A7C15ull + b + 0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

cv::Mat expose(const cv::Mat& linear, const SensorOptions& o, std::uint64_t seed) {
  std::string why;
  if (!o.IsValid(&why)) throw Error(ErrorKind::usage, "sensor options", why);
  CV_Assert(linear.depth() == CV_32F);
  const int channels = linear.channels();
  // The noise image is working memory: kept per thread between frames (a fresh one page-faults
  // its megabytes in on every frame). The draws are the same for the same seed either way.
  // (A local header on the buffer: the row loop below runs on other threads, where the name of a
  // thread_local would mean their own.)
  thread_local cv::Mat kept_noise;
  kept_noise.create(linear.size(), linear.type());
  cv::Mat normal = kept_noise;
  if (o.noise) {
    cv::RNG rng(seed ? seed : 1);
    rng.fill(normal, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(1));
  }
  const double max_value = o.bit_depth == 8 ? 255.0 : 65535.0;
  cv::Mat out(linear.size(), CV_MAKETYPE(o.bit_depth == 8 ? CV_8U : CV_16U, channels));
  const double inv_gamma = 1.0 / o.response_gamma;
  // pow(s, 1) is s exactly, so a linear camera (the range camera) skips the costly call.
  const bool linear_response = inv_gamma == 1.0;
  const double read_variance = o.read_noise_e * o.read_noise_e;
  const int n = linear.cols * channels;
  cv::parallel_for_(cv::Range(0, linear.rows), [&](const cv::Range& range) {
    for (int y = range.start; y < range.end; ++y) {
      const float* in = linear.ptr<float>(y);
      const float* nz = normal.ptr<float>(y);
      std::uint8_t* out8 = o.bit_depth == 8 ? out.ptr<std::uint8_t>(y) : nullptr;
      std::uint16_t* out16 = o.bit_depth == 8 ? nullptr : out.ptr<std::uint16_t>(y);
      for (int i = 0; i < n; ++i) {
        double e = std::max(0.0, static_cast<double>(in[i])) * o.full_well_e;
        if (o.noise) e += nz[i] * std::sqrt(e + read_variance);
        const double signal = std::clamp(e / o.full_well_e, 0.0, 1.0);
        const double v = (linear_response ? signal : std::pow(signal, inv_gamma)) * max_value;
        // std::round for 0 <= v <= 65535 (half away from zero), without the library call:
        // truncation is floor here and v - floor(v) is exact.
        const int whole = static_cast<int>(v);
        const int q = whole + (v - whole >= 0.5 ? 1 : 0);
        if (out8) out8[i] = static_cast<std::uint8_t>(q);
        else out16[i] = static_cast<std::uint16_t>(q);
      }
    }
  });
  return out;
}

}  // namespace facecap::sim
