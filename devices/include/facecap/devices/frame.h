#pragma once
// A frame and what is known about how it was taken.

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

namespace facecap::devices {

enum class PixelFormat { mono8, mono16, bgr8, yuyv, mjpeg, rgb8, bayer_rg8, bayer_gr8, bayer_gb8, bayer_bg8 };
enum class TriggerSource { free_run, software, hardware };

std::string_view to_string(PixelFormat format) noexcept;
std::string_view to_string(TriggerSource trigger) noexcept;
// Throws facecap::Error (usage) for a name that is not a PixelFormat.
PixelFormat pixel_format_from_string(std::string_view name);

struct FrameMetadata {
  std::uint64_t sequence = 0;            // the device's frame counter (rising; gaps mean drops)
  std::int64_t device_timestamp_ns = 0;  // in `clock_domain`
  std::string clock_domain;              // e.g. "aravis:<device id>", "sim", "CLOCK_MONOTONIC"
  std::int64_t host_arrival_ns = 0;      // CLOCK_MONOTONIC when the host had the whole frame
  double exposure_us = 0;
  double gain_db = 0;
  TriggerSource trigger = TriggerSource::free_run;
  PixelFormat pixel_format = PixelFormat::mono8;  // as delivered by the device, before conversion
  int pattern_index = -1;                         // the projector pattern lit during exposure, -1 if none
};

// The image is converted for use: mono8/mono16 as CV_8UC1/CV_16UC1, colour as CV_8UC3 BGR.
struct Frame {
  cv::Mat image;
  FrameMetadata meta;
};

// CLOCK_MONOTONIC now, in nanoseconds: the host clock of every FrameMetadata.
std::int64_t monotonic_now_ns();

}  // namespace facecap::devices
