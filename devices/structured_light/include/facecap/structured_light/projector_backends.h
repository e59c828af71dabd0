#pragma once
// Projector backends of the structured-light range finder.
//
//   x11://DISPLAY[?screen=N&settle_ms=M]   a display projector: a full-screen, override-redirect
//       window on X display DISPLAY (e.g. x11://:0, x11://host:1.0) and screen N, patterns written
//       pixel for pixel into a TrueColor visual (no scaling, no colour management), show() returning
//       after XSync plus the settle delay (default 50 ms: one or two frames of display lag).
//   dlpc350://[SERIAL]                     a TI DLPC350 (LightCrafter 4500) over USB HID (libusb),
//       see dlpc350.h; it lists nothing when no such device is plugged in.
//
// register_projector_backends() adds both to the registry (backend.h); call it at start-up.

#include <memory>

#include "facecap/devices/backend.h"
#include "facecap/devices/projector.h"

namespace facecap::structured_light {

void register_projector_backends();

// Opens an x11:// display projector directly. Throws facecap::Error: device_not_found (no such display
// or screen), unsupported_setting (a visual that is not 24-bit TrueColor), usage (bad parameters).
std::unique_ptr<devices::Projector> open_x11_projector(const devices::DeviceUri& uri);

}  // namespace facecap::structured_light
