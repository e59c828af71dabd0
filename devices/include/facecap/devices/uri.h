#pragma once
// Device URIs (docs/devices.md): BACKEND://ID[?key=value&...].

#include <map>
#include <string>

namespace facecap::devices {

struct DeviceUri {
  std::string backend;                        // "aravis", "v4l2", "libcamera", "sim", "replay", ...
  std::string id;                             // the backend's stable id, may contain '/'
  std::map<std::string, std::string> params;  // the query, percent-decoded

  std::string to_string() const;
  // A query value, or `fallback` when absent.
  std::string param(const std::string& key, const std::string& fallback = {}) const;
};

// Throws facecap::Error (usage) naming the URI and what is wrong with it.
DeviceUri parse_device_uri(const std::string& text);

}  // namespace facecap::devices
