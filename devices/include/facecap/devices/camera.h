#pragma once
// The camera interface every backend implements (aravis, v4l2, libcamera, sim, replay).
//
// Ownership: open_camera() returns the only handle; destroying it stops streaming and releases the
// device. Threads: a Camera is used from one thread at a time; a backend that receives frames on
// its own thread hands them over inside next_frame(). Errors: every call may throw facecap::Error
// with a device kind (device_not_found, device_busy, timeout, disconnected, unsupported_setting,
// incomplete_frame); a damaged frame is never returned as a good one.

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "facecap/devices/frame.h"

namespace facecap::devices {

struct CameraInfo {
  std::string uri;  // the URI that opens this device again
  std::string vendor;
  std::string model;
  std::string serial;
  int sensor_width = 0;
  int sensor_height = 0;
  std::vector<PixelFormat> pixel_formats;
};

// What a stream has delivered and lost since open. Backends fill what they know; the rest stays 0.
struct StreamStats {
  std::uint64_t frames_delivered = 0;   // good frames returned by next_frame()
  std::uint64_t frames_incomplete = 0;  // frames that arrived damaged and were dropped, never delivered
  std::uint64_t frames_missing = 0;     // gaps in the device's frame counter between delivered frames
  std::uint64_t packets_missing = 0;    // transport packets never received (GigE Vision)
  std::uint64_t packets_resent = 0;     // transport packets recovered by resend requests
  std::uint64_t resend_requests = 0;
  std::uint64_t image_copies = 0;       // whole-image copies/conversions made on the host
};

class Camera {
 public:
  virtual ~Camera() = default;

  virtual CameraInfo info() const = 0;

  virtual void set_exposure_us(double exposure_us) = 0;
  virtual void set_gain_db(double gain_db) = 0;
  virtual void set_pixel_format(PixelFormat format) = 0;
  virtual void set_trigger(TriggerSource trigger) = 0;

  // Streaming: start() allocates `buffer_count` buffers and arms acquisition; next_frame() waits
  // for the next complete frame; stop() ends acquisition and drops queued frames.
  virtual void start(int buffer_count = 4) = 0;
  virtual Frame next_frame(std::chrono::milliseconds timeout) = 0;
  virtual void stop() = 0;
  // Fires one exposure when the trigger is TriggerSource::software; does nothing otherwise.
  virtual void trigger_software() = 0;

  // One still: start, (trigger), wait, stop. Backends may do better.
  virtual Frame capture(std::chrono::milliseconds timeout);

  // Counters since the camera was opened (delivered, damaged, lost). Default: nothing known.
  virtual StreamStats stream_stats() const { return {}; }
};

}  // namespace facecap::devices
