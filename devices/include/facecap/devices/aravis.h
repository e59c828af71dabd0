#pragma once
// aravis:// — GigE Vision and USB3 Vision cameras through Aravis (devices/aravis/).
//
// URI: aravis://DEVICE_ID[?key=value...], DEVICE_ID as Aravis lists it ("Aravis-Fake-GV01",
// "Basler-12345678", the in-process fake "Fake_1"). Keys:
//   resend=on|off            GigE packet resend requests (default on)
//   packet_size=N            GVSP packet size in bytes (default: negotiated by Aravis)
//   packet_timeout_us=N      wait for a missing packet before asking again (Aravis default 20 ms)
//   frame_retention_us=N     give up on an incomplete frame after this long (Aravis default 100 ms)
//   socket_buffer=BYTES      UDP receive buffer (default: 4 frames, at least 1 MiB; capped by the kernel)
//   packet_socket=auto|off   Aravis's PF_PACKET receiver (auto: on, except for a camera on loopback)
//   width=N&height=N         region of interest from the sensor's top-left corner
//   trigger=free_run|software|hardware   initial trigger mode (default free_run)
//   trigger_line=NAME        the hardware trigger input (default: the first non-software source)
//   frame_rate=HZ            acquisition frame rate where the camera has one
//   projector=URI            opened as a range finder: this camera beside that projector, frames
//                            tagged with the pattern lit at each software trigger
//                            (paired_range_finder.h); percent-encode '?', '&', '=' inside URI
//
// Frames: a buffer Aravis marks anything but complete (missing packets, timeout, size mismatch)
// is counted in StreamStats::frames_incomplete, recycled, and never returned. A lost control
// channel (Aravis's "control-lost" signal, or a register read that fails while no frame comes)
// is reported as ErrorKind::disconnected.

#include <memory>

#include "facecap/devices/backend.h"

namespace facecap::devices {

struct AravisBackendOptions {
  // Switch on Aravis's in-process "Fake" interface (device id "Fake_1"), as Aravis's own tests
  // do. Off in production: the fake would otherwise show up in every device list.
  bool enable_fake_interface = false;
};

std::unique_ptr<Backend> make_aravis_backend(const AravisBackendOptions& options = {});

}  // namespace facecap::devices
