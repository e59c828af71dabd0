#include "facecap/devices/hardware.h"

#include "facecap/devices/aravis.h"
#include "facecap/devices/recording.h"

namespace facecap::devices {

void register_hardware_backends() {
  register_backend(make_aravis_backend());
  register_backend(make_replay_backend());
}

}  // namespace facecap::devices
