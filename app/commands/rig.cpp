// facecap rig show RIG.yaml: what a rig file holds.
#include <Eigen/Geometry>
#include <cmath>
#include <iomanip>

#include <sstream>

#include "steps.h"
#include "facecap/core/rig.h"

namespace facecap::app {
namespace {

constexpr double kDeg = 180.0 / M_PI;

nlohmann::json device_json(const RigDevice& d) {
  const auto& p = d.model.params();
  const Eigen::AngleAxisd aa(d.rig_from_device.rotation);
  const Eigen::Vector3d rvec = aa.axis() * aa.angle();
  nlohmann::json j = {
      {"name", d.name},
      {"kind", std::string(to_string(d.kind))},
      {"image_width", d.model.width()},
      {"image_height", d.model.height()},
      {"fx", p[0]}, {"fy", p[1]}, {"cx", p[2]}, {"cy", p[3]},
      {"distortion", {{"k1", p[4]}, {"k2", p[5]}, {"p1", p[6]}, {"p2", p[7]}, {"k3", p[8]}}},
      {"rig_from_device", {{"translation_m", {d.rig_from_device.translation.x(), d.rig_from_device.translation.y(),
                                               d.rig_from_device.translation.z()}},
                           {"rotation_vector_rad", {rvec.x(), rvec.y(), rvec.z()}},
                           {"rotation_angle_deg", aa.angle() * kDeg}}},
  };
  if (d.params_stddev) j["intrinsics_stddev"] = *d.params_stddev;
  if (d.pose_stddev) j["rig_from_device_stddev"] = *d.pose_stddev;
  if (d.rms_reprojection_px) j["rms_reprojection_px"] = *d.rms_reprojection_px;
  return j;
}

void print_human(std::ostream& out, const std::string& path, const Rig& rig) {
  out << path << ": " << rig.devices.size() << " device(s), version " << Rig::kVersion << "\n";
  out << std::fixed;
  for (const RigDevice& d : rig.devices) {
    const auto& p = d.model.params();
    const Eigen::AngleAxisd aa(d.rig_from_device.rotation);
    const Eigen::Vector3d t = d.rig_from_device.translation * 1000.0;
    out << "\n" << d.name << " (" << to_string(d.kind) << ", " << d.model.width() << "x" << d.model.height() << " px)\n";
    out << std::setprecision(2) << "  focal length   fx " << p[0] << "  fy " << p[1] << " px\n";
    out << "  principal pt   cx " << p[2] << "  cy " << p[3] << " px\n";
    out << std::setprecision(5) << "  distortion     k1 " << p[4] << "  k2 " << p[5] << "  p1 " << p[6] << "  p2 " << p[7]
        << "  k3 " << p[8] << "\n";
    out << std::setprecision(1) << "  position       " << t.x() << ", " << t.y() << ", " << t.z()
        << " mm in the rig frame (" << t.norm() << " mm from its origin)\n";
    out << std::setprecision(3) << "  rotation       " << aa.angle() * kDeg << " deg about (" << aa.axis().x() << ", "
        << aa.axis().y() << ", " << aa.axis().z() << ")\n";
    if (d.rms_reprojection_px) out << "  reprojection   " << *d.rms_reprojection_px << " px RMS\n";
    if (d.params_stddev) {
      out << std::setprecision(3) << "  1-sigma        fx " << (*d.params_stddev)[0] << "  fy " << (*d.params_stddev)[1]
          << "  cx " << (*d.params_stddev)[2] << "  cy " << (*d.params_stddev)[3] << " px\n";
    }
  }
  for (const auto& [key, value] : rig.provenance) out << "\n" << key << ": " << value;
  if (!rig.provenance.empty()) out << "\n";
}

}  // namespace

CommandResult rig_show_step(const std::string& path) {
  const Rig rig = read_rig_file(path);
  CommandResult r;
  r.json = {{"file", path}, {"version", Rig::kVersion}, {"devices", nlohmann::json::array()}};
  for (const RigDevice& d : rig.devices) r.json["devices"].push_back(device_json(d));
  if (!rig.provenance.empty()) r.json["provenance"] = rig.provenance;
  std::ostringstream human;
  print_human(human, path, rig);
  r.human = human.str();
  return r;
}

void add_rig_commands(CLI::App& root, Context& ctx) {
  CLI::App* rig_group = root.add_subcommand("rig", "inspect rig files");
  rig_group->require_subcommand(1);
  CLI::App* show = rig_group->add_subcommand("show", "what a rig file holds: devices, intrinsics, extrinsics");
  auto path = std::make_shared<std::string>();
  show->add_option("RIG.yaml", *path, "the rig file")->required();
  show->callback([&ctx, path] { ctx.action = [&ctx, path] { return ctx.finish(rig_show_step(*path)); }; });
}

}  // namespace facecap::app
