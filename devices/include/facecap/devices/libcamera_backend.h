#pragma once
// libcamera:// — cameras behind libcamera's CameraManager (devices/libcamera/).
//
// URI: libcamera://ID, ID being libcamera's Camera::id() as enumerate() lists it. Still capture
// uses the StillCapture stream role in the first of mono8, YUYV, MJPEG, BGR888 the pipeline
// offers (or the one set with set_pixel_format). The CameraManager is started on first use with
// a bounded wait (2 s): where it fails or hangs (no media devices, a sandbox), the backend lists
// nothing and says so in the debug log; it never blocks the program.

#include <memory>

#include "facecap/devices/backend.h"

namespace facecap::devices {

std::unique_ptr<Backend> make_libcamera_backend();

}  // namespace facecap::devices
