#pragma once
// A base for the tests' own cameras: it accepts every setting and has no stream to set up or tear
// down, so a fake overrides only what it scripts (next_frame_device, info, and what it records).
// Header-only, for tests that link facecap::devices.

#include "facecap/devices/camera.h"

namespace facecap::test {

class AcceptingCamera : public devices::Camera {
 protected:
  void set_exposure_us_device(double) override {}
  void set_gain_db_device(double) override {}
  void set_pixel_format_device(devices::PixelFormat) override {}
  void set_trigger_device(devices::TriggerSource) override {}
  void start_device(int) override {}
  void stop_device() noexcept override {}
  void trigger_software_device() override {}
};

}  // namespace facecap::test
