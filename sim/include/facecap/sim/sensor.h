#pragma once
// The virtual sensor: from linear irradiance to the numbers a camera delivers. Photo-electrons with
// shot noise (Poisson, drawn as its Gaussian limit at these counts), read noise, full-well
// clipping, the camera's response curve (gamma) and 8- or 16-bit quantisation.

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

namespace facecap::sim {

struct SensorOptions {
  double full_well_e = 10000;  // electrons at a linear signal of 1.0
  double read_noise_e = 3.0;   // RMS electrons
  double response_gamma = 1.0; // delivered value = signal^(1/gamma): 2.2 for a photo camera, 1 for machine vision
  int bit_depth = 8;           // 8 or 16
  bool noise = true;           // false: quantisation only (for tests that need the clean image)

  bool IsValid(std::string* error) const;
};

// `linear` is CV_32FC1 or CV_32FC3, 1.0 = full well. Returns CV_8U or CV_16U with as many channels.
// The noise is drawn from `seed` alone, so a frame is a pure function of its inputs.
cv::Mat expose(const cv::Mat& linear, const SensorOptions& options, std::uint64_t seed);

// Mixes several numbers into one seed (SplitMix64 steps): device, take, frame index...
std::uint64_t mix_seed(std::uint64_t a, std::uint64_t b);

}  // namespace facecap::sim
