// Frame metadata's names (frame.h): pixel formats and trigger sources as they appear in files and
// on the command line, and the host clock every frame's arrival time is read on.
#include "facecap/devices/frame.h"

#include <ctime>

#include "facecap/core/error.h"

namespace facecap::devices {

std::int64_t monotonic_now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

std::string_view to_string(PixelFormat format) noexcept {
  switch (format) {
    case PixelFormat::mono8: return "mono8";
    case PixelFormat::mono16: return "mono16";
    case PixelFormat::bgr8: return "bgr8";
    case PixelFormat::yuyv: return "yuyv";
    case PixelFormat::mjpeg: return "mjpeg";
    case PixelFormat::rgb8: return "rgb8";
    case PixelFormat::bayer_rg8: return "bayer_rg8";
    case PixelFormat::bayer_gr8: return "bayer_gr8";
    case PixelFormat::bayer_gb8: return "bayer_gb8";
    case PixelFormat::bayer_bg8: return "bayer_bg8";
  }
  return "mono8";
}

PixelFormat pixel_format_from_string(std::string_view name) {
  for (PixelFormat f : {PixelFormat::mono8, PixelFormat::mono16, PixelFormat::bgr8, PixelFormat::yuyv,
                        PixelFormat::mjpeg, PixelFormat::rgb8, PixelFormat::bayer_rg8, PixelFormat::bayer_gr8,
                        PixelFormat::bayer_gb8, PixelFormat::bayer_bg8}) {
    if (to_string(f) == name) return f;
  }
  throw Error(ErrorKind::usage, std::string(name), "unknown pixel format");
}

std::string_view to_string(TriggerSource trigger) noexcept {
  switch (trigger) {
    case TriggerSource::free_run: return "free_run";
    case TriggerSource::software: return "software";
    case TriggerSource::hardware: return "hardware";
  }
  return "free_run";
}

}  // namespace facecap::devices
