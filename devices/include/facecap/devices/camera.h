#pragma once
// The camera interface every backend implements (aravis, v4l2, libcamera, sim, replay).
//
// The base owns the streaming state, the way libcamera's PipelineHandler owns a camera's request
// state: the public calls are not virtual; each checks the state and then calls the backend's
// protected *_device method (docs/backends.md says how a backend implements them).
//
//   idle --start()--> streaming --stop()--> idle
//   next_frame() and trigger_software() only while streaming; start() and capture() only while idle.
//
// Misuse: a call in the wrong state (next_frame() or trigger_software() before start(), start()
// or capture() while streaming) is a bug of the calling program, whatever the device, so every
// backend reports it the same way: facecap::Error with ErrorKind::internal (exit 70,
// docs/errors.md), and the device is not touched. stop() on an idle camera is allowed and does
// nothing, so cleanup code may always call it. A backend may declare settings it cannot change
// while streaming (fix_while_streaming); changing one then is refused by the base with
// ErrorKind::unsupported_setting, since whether it is allowed depends on the device.
//
// Ownership: open_camera() returns the only handle; destroying it stops streaming and releases the
// device (each backend's destructor does this: the base's destructor runs after the backend's part
// is gone, so it cannot). Threads: every call runs on the caller's thread, and so does the
// *_device method it calls; the base holds no lock, so a Camera is used from one thread at a time
// (a caller that hands it between threads serialises the calls itself). A backend that receives
// frames on its own thread (Aravis's stream thread, libcamera's completion thread) hands them
// over inside next_frame(). Errors: every call may throw facecap::Error with a device kind
// (device_not_found, device_busy, timeout, disconnected, unsupported_setting, incomplete_frame);
// a damaged frame is never returned as a good one. A call that throws leaves the state as it was:
// a start() that fails leaves the camera idle, a next_frame() that fails leaves it streaming.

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

// The settings a backend may declare fixed while streaming (Camera::fix_while_streaming).
enum class CameraSetting { exposure, gain, pixel_format, trigger };

class Camera {
 public:
  virtual ~Camera() = default;

  virtual CameraInfo info() const = 0;

  // Settings, while idle or streaming (unless the backend fixed one while streaming).
  void set_exposure_us(double exposure_us);
  void set_gain_db(double gain_db);
  void set_pixel_format(PixelFormat format);
  void set_trigger(TriggerSource trigger);

  // Streaming: start() (idle only) allocates `buffer_count` buffers and arms acquisition;
  // next_frame() (streaming only) waits for the next complete frame; stop() ends acquisition and
  // drops queued frames (a no-op when idle; it never throws, so destructors and cleanup may call it).
  void start(int buffer_count = 4);
  Frame next_frame(std::chrono::milliseconds timeout);
  void stop() noexcept;
  // Streaming only: fires one exposure when the trigger is TriggerSource::software; does nothing
  // otherwise.
  void trigger_software();

  // One still from an idle camera: start, trigger, wait, stop; the camera is idle again after it,
  // whether it returns or throws.
  Frame capture(std::chrono::milliseconds timeout);

  // True between a start() that returned and the next stop().
  bool streaming() const noexcept { return streaming_; }

  // Counters since the camera was opened (delivered, damaged, lost). Default: nothing known.
  virtual StreamStats stream_stats() const { return {}; }

 protected:
  // What a backend implements. The base calls each only in the right state: next_frame_device()
  // and trigger_software_device() only between a start_device() that returned and the next
  // stop_device(); start_device() only while idle. A start_device() that throws must leave
  // nothing allocated (the camera stays idle and stop_device() will not be called).
  virtual void set_exposure_us_device(double exposure_us) = 0;
  virtual void set_gain_db_device(double gain_db) = 0;
  virtual void set_pixel_format_device(PixelFormat format) = 0;
  virtual void set_trigger_device(TriggerSource trigger) = 0;
  virtual void start_device(int buffer_count) = 0;
  virtual Frame next_frame_device(std::chrono::milliseconds timeout) = 0;
  // Releases the stream whatever the device says (a device that is gone cannot refuse).
  virtual void stop_device() noexcept = 0;
  virtual void trigger_software_device() = 0;

  // Declares, from the backend's constructor, a setting the device cannot change while streaming.
  void fix_while_streaming(CameraSetting setting) noexcept;

 private:
  void require_streaming(const char* call) const;
  void require_idle(const char* call) const;
  void require_changeable(CameraSetting setting) const;

  bool streaming_ = false;
  unsigned fixed_while_streaming_ = 0;  // one bit per CameraSetting
};

}  // namespace facecap::devices
