// The Camera base (camera.h).
#include "facecap/devices/camera.h"

#include "facecap/core/error.h"

namespace facecap::devices {

Frame Camera::capture(std::chrono::milliseconds timeout) {
  start(1);
  try {
    trigger_software();
    Frame frame = next_frame(timeout);
    stop();
    return frame;
  } catch (...) {
    try {
      stop();
    } catch (...) {
      // The first error is the one worth reporting.
    }
    throw;
  }
}

}  // namespace facecap::devices
