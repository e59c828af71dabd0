#pragma once
// A rig: the still camera, the range finder's camera and its projector, each with intrinsics and
// its pose in the rig frame (the photo camera's frame). Read and written as the rig file of
// docs/formats.md (OpenCV FileStorage YAML, readable by cv2.FileStorage).

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "facecap/core/camera_model.h"
#include "facecap/core/rigid3.h"

namespace facecap {

enum class DeviceKind { camera, projector };

std::string_view to_string(DeviceKind kind) noexcept;

struct RigDevice {
  std::string name;  // "photo", "range_camera", "range_projector" in a standard rig
  DeviceKind kind = DeviceKind::camera;
  CameraModel model;
  Rigid3d rig_from_device;

  // Optional figures a calibration leaves beside the parameters. A reader keeps those it knows,
  // so a rig file survives a read/write round trip; it ignores keys it does not know.
  std::optional<CameraModel::Params> params_stddev;  // one standard deviation per intrinsic
  std::optional<std::array<double, 6>> pose_stddev;  // rotation (rad, axis-angle) then translation (m)
  std::optional<double> rms_reprojection_px;
};

struct Rig {
  static constexpr int kVersion = 1;
  std::vector<RigDevice> devices;
  std::map<std::string, std::string> provenance;  // when and from what it was solved (free text)

  const RigDevice* find(std::string_view name) const;
  // The device, or facecap::Error (inconsistent) naming what is missing.
  const RigDevice& require(std::string_view name) const;
};

// Reads a rig file. Throws facecap::Error: file_not_found, malformed (naming the key and device),
// unsupported_version (a `version` other than 1 or a `format` other than facecap-rig).
Rig read_rig_file(const std::filesystem::path& path);
Rig parse_rig(const std::string& yaml_text, const std::string& source_name);

// Writes a rig file atomically (a reader never sees half a file). Throws facecap::Error (io).
void write_rig_file(const Rig& rig, const std::filesystem::path& path);
std::string format_rig(const Rig& rig);

}  // namespace facecap
