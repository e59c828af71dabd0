// The backend registry (backend.h): one backend per URI scheme, registered at start-up, and the
// open_* calls that find the backend of a URI.
#include "facecap/devices/backend.h"

#include <map>

#include "facecap/core/error.h"

namespace facecap::devices {
namespace {

std::map<std::string, std::unique_ptr<Backend>>& registry() {
  static std::map<std::string, std::unique_ptr<Backend>> backends;
  return backends;
}

Backend& backend_for(const DeviceUri& uri, const std::string& text) {
  auto& backends = registry();
  const auto it = backends.find(uri.backend);
  if (it == backends.end()) {
    std::string known;
    for (const auto& [scheme, backend] : backends) known += (known.empty() ? "" : ", ") + scheme;
    throw Error(ErrorKind::device_not_found, text,
                "no backend '" + uri.backend + "' in this build (known: " + (known.empty() ? "none" : known) + ")");
  }
  return *it->second;
}

}  // namespace

std::string_view to_string(DeviceRole role) noexcept {
  switch (role) {
    case DeviceRole::camera: return "camera";
    case DeviceRole::projector: return "projector";
    case DeviceRole::range_finder: return "range_finder";
  }
  return "camera";
}

std::unique_ptr<Camera> Backend::open_camera(const DeviceUri& uri) {
  throw Error(ErrorKind::unsupported_setting, uri.to_string(), "backend '" + scheme() + "' has no cameras");
}
std::unique_ptr<Projector> Backend::open_projector(const DeviceUri& uri) {
  throw Error(ErrorKind::unsupported_setting, uri.to_string(), "backend '" + scheme() + "' has no projectors");
}
RangeFinderDevices Backend::open_range_finder(const DeviceUri& uri) {
  throw Error(ErrorKind::unsupported_setting, uri.to_string(), "backend '" + scheme() + "' has no range finders");
}

void register_backend(std::unique_ptr<Backend> backend) {
  const std::string scheme = backend->scheme();
  registry()[scheme] = std::move(backend);
}

std::vector<std::string> registered_schemes() {
  std::vector<std::string> out;
  for (const auto& [scheme, backend] : registry()) out.push_back(scheme);
  return out;
}

std::unique_ptr<Camera> open_camera(const std::string& uri) {
  const DeviceUri parsed = parse_device_uri(uri);
  return backend_for(parsed, uri).open_camera(parsed);
}

std::unique_ptr<Projector> open_projector(const std::string& uri) {
  const DeviceUri parsed = parse_device_uri(uri);
  return backend_for(parsed, uri).open_projector(parsed);
}

RangeFinderDevices open_range_finder(const std::string& uri) {
  const DeviceUri parsed = parse_device_uri(uri);
  return backend_for(parsed, uri).open_range_finder(parsed);
}

std::vector<DeviceListing> list_devices() {
  std::vector<DeviceListing> all;
  for (const auto& [scheme, backend] : registry()) {
    auto found = backend->enumerate();
    all.insert(all.end(), std::make_move_iterator(found.begin()), std::make_move_iterator(found.end()));
  }
  return all;
}

}  // namespace facecap::devices
