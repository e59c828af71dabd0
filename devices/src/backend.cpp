#include "facecap/devices/backend.h"

#include <ctime>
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

std::int64_t monotonic_now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

std::string_view to_string(PixelFormat format) noexcept {
  switch (format) {
    case PixelFormat::mono8: return "mono8";
    case PixelFormat::mono16: return "mono16";
    case PixelFormat::bgr8: return "bgr8";
    case PixelFormat::yuyv: return "yuyv";
    case PixelFormat::mjpeg: return "mjpeg";
    case PixelFormat::rgb8: return "rgb8";
    case PixelFormat::bayer_rg8: return "bayer_rg8";
    case PixelFormat::bayer_gr8: return "bayer_gr8";
    case PixelFormat::bayer_gb8: return "bayer_gb8";
    case PixelFormat::bayer_bg8: return "bayer_bg8";
  }
  return "mono8";
}

PixelFormat pixel_format_from_string(std::string_view name) {
  for (PixelFormat f : {PixelFormat::mono8, PixelFormat::mono16, PixelFormat::bgr8, PixelFormat::yuyv,
                        PixelFormat::mjpeg, PixelFormat::rgb8, PixelFormat::bayer_rg8, PixelFormat::bayer_gr8,
                        PixelFormat::bayer_gb8, PixelFormat::bayer_bg8}) {
    if (to_string(f) == name) return f;
  }
  throw Error(ErrorKind::usage, std::string(name), "unknown pixel format");
}

std::string_view to_string(TriggerSource trigger) noexcept {
  switch (trigger) {
    case TriggerSource::free_run: return "free_run";
    case TriggerSource::software: return "software";
    case TriggerSource::hardware: return "hardware";
  }
  return "free_run";
}

}  // namespace facecap::devices
