#include "facecap/devices/hardware.h"

#include "facecap/devices/aravis.h"
#include "facecap/devices/libcamera_backend.h"
#include "facecap/devices/recording.h"
#include "facecap/devices/v4l2.h"

namespace facecap::devices {

void register_hardware_backends() {
  register_backend(make_aravis_backend());
  register_backend(make_v4l2_backend());
  register_backend(make_libcamera_backend());
  register_backend(make_replay_backend());
}

}  // namespace facecap::devices
