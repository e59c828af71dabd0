#include "facecap/calib/rig_update.h"

#include <chrono>
#include <cmath>
#include <ctime>
#include <optional>

namespace facecap::calib {
namespace {

std::string utc_now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

template <typename A>
std::optional<A> finite_or_none(const std::optional<A>& values) {
  if (!values) return std::nullopt;
  for (double v : *values)
    if (!std::isfinite(v)) return std::nullopt;
  return values;
}

}  // namespace

Rig rig_to_update(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) return read_rig_file(path);
  return Rig{};
}

RigDevice& set_camera(Rig& rig, const std::string& name, const CameraCalibrationSummary& solved) {
  RigDevice* device = nullptr;
  for (RigDevice& d : rig.devices)
    if (d.name == name) device = &d;
  if (!device) {
    rig.devices.push_back({});
    device = &rig.devices.back();
    device->name = name;
  }
  device->kind = DeviceKind::camera;
  device->model = solved.model;
  device->params_stddev = finite_or_none(std::optional<CameraModel::Params>(solved.stddev));
  device->rms_reprojection_px = solved.rms_px;
  return *device;
}

void drop_undetermined_sigmas(Rig& rig) {
  for (RigDevice& d : rig.devices) {
    d.params_stddev = finite_or_none(d.params_stddev);
    d.pose_stddev = finite_or_none(d.pose_stddev);
  }
}

void stamp_provenance(Rig& rig, const std::string& solved_by) {
  rig.provenance["solved_at"] = utc_now();
  rig.provenance["solved_by"] = solved_by;
}

}  // namespace facecap::calib
