// The Camera base (camera.h): the streaming state, checked once here for every backend.
#include "facecap/devices/camera.h"

#include "facecap/core/error.h"

namespace facecap::devices {
namespace {

unsigned bit(CameraSetting setting) { return 1u << static_cast<unsigned>(setting); }

}  // namespace

void Camera::require_streaming(const char* call) const {
  if (streaming_) return;
  throw Error(ErrorKind::internal, info().uri,
              std::string(call) + " while the camera is idle: call start() first (a bug of the calling program)");
}

void Camera::require_idle(const char* call) const {
  if (!streaming_) return;
  throw Error(ErrorKind::internal, info().uri,
              std::string(call) + " while the camera is streaming: call stop() first (a bug of the calling program)");
}

void Camera::require_changeable(CameraSetting setting) const {
  if (!streaming_ || (fixed_while_streaming_ & bit(setting)) == 0) return;
  static constexpr const char* kNames[] = {"exposure", "gain", "pixel format", "trigger"};
  throw Error(ErrorKind::unsupported_setting, info().uri,
              std::string("the camera cannot change its ") + kNames[static_cast<int>(setting)] +
                  " while streaming; stop() first");
}

void Camera::fix_while_streaming(CameraSetting setting) noexcept { fixed_while_streaming_ |= bit(setting); }

// Settings go to the device unless the backend fixed them while streaming.
void Camera::set_exposure_us(double v) {
  require_changeable(CameraSetting::exposure);
  set_exposure_us_device(v);
}

void Camera::set_gain_db(double v) {
  require_changeable(CameraSetting::gain);
  set_gain_db_device(v);
}

void Camera::set_pixel_format(PixelFormat v) {
  require_changeable(CameraSetting::pixel_format);
  set_pixel_format_device(v);
}

void Camera::set_trigger(TriggerSource v) {
  require_changeable(CameraSetting::trigger);
  set_trigger_device(v);
}

void Camera::start(int buffer_count) {
  require_idle("start()");
  start_device(buffer_count);
  streaming_ = true;
}

Frame Camera::next_frame(std::chrono::milliseconds timeout) {
  require_streaming("next_frame()");
  return next_frame_device(timeout);
}

void Camera::stop() noexcept {
  if (!streaming_) return;
  streaming_ = false;
  stop_device();
}

void Camera::trigger_software() {
  require_streaming("trigger_software()");
  trigger_software_device();
}

Frame Camera::capture(std::chrono::milliseconds timeout) {
  require_idle("capture()");
  start(1);
  try {
    trigger_software();
    Frame frame = next_frame(timeout);
    stop();
    return frame;
  } catch (...) {
    stop();
    throw;
  }
}

}  // namespace facecap::devices
