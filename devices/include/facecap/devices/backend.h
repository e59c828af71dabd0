#pragma once
// Backends and the registry that opens devices by URI.
//
// A backend owns one URI scheme. It lists what it can see and opens devices; it never crashes or
// hangs when its hardware is absent, it just lists nothing. Backends are registered explicitly at
// start-up (the executable and each test call the register functions), so linking a library never
// changes behaviour behind anyone's back.

#include <memory>
#include <string>
#include <vector>

#include "facecap/devices/camera.h"
#include "facecap/devices/projector.h"
#include "facecap/devices/uri.h"

namespace facecap::devices {

enum class DeviceRole { camera, projector, range_finder };
std::string_view to_string(DeviceRole role) noexcept;

struct DeviceListing {
  std::string uri;
  DeviceRole role = DeviceRole::camera;
  std::string description;  // vendor and model, one line
};

// A range finder: a camera and a projector used together (Danae-R style). The camera records the
// projector's pattern index in every frame's metadata.
struct RangeFinderDevices {
  std::unique_ptr<Camera> camera;
  std::unique_ptr<Projector> projector;
};

class Backend {
 public:
  virtual ~Backend() = default;
  virtual std::string scheme() const = 0;  // "aravis", "sim", ...
  // Everything this backend can see now. Must return quickly, and empty without hardware.
  virtual std::vector<DeviceListing> enumerate() = 0;
  // Each throws facecap::Error (device_not_found) when the URI names nothing this backend has,
  // and (unsupported_setting) when the backend has no such role.
  virtual std::unique_ptr<Camera> open_camera(const DeviceUri& uri);
  virtual std::unique_ptr<Projector> open_projector(const DeviceUri& uri);
  virtual RangeFinderDevices open_range_finder(const DeviceUri& uri);
};

// Adds a backend; a second one for the same scheme replaces the first. Not thread-safe: register
// at start-up.
void register_backend(std::unique_ptr<Backend> backend);
std::vector<std::string> registered_schemes();

// Open by URI. Throws facecap::Error: usage (malformed URI), device_not_found (unknown scheme or id).
std::unique_ptr<Camera> open_camera(const std::string& uri);
std::unique_ptr<Projector> open_projector(const std::string& uri);
RangeFinderDevices open_range_finder(const std::string& uri);

// Every device of every registered backend.
std::vector<DeviceListing> list_devices();

}  // namespace facecap::devices
