// facecap demo [--out DIR]: the main job on the embedded default, stage by stage. Stages whose
// code has not landed yet are listed as such, plainly, rather than faked.
#include <filesystem>

#include "../cli.h"
#include "facecap/core/rig.h"
#include "facecap/core/file_io.h"
#include <spdlog/spdlog.h>

namespace facecap::app {
namespace {

struct Stage {
  std::string name;
  std::function<std::string(const std::filesystem::path&)> run;  // empty: not available yet
};

// A rig that looks like a real face rig (CONTRACT.md §3 layout): photo camera at the rig origin,
// range camera 0.12 m to its left, projector 0.25 m from the range camera, all toed in towards a
// subject at 0.7 m. It stands in for the calibrated rig until the virtual rig calibrates itself.
Rig example_rig() {
  auto toward_subject = [](const Eigen::Vector3d& position) {
    const Eigen::Vector3d target(0, 0, 0.7);
    const Eigen::Vector3d z = (target - position).normalized();
    const Eigen::Vector3d x = Eigen::Vector3d::UnitY().cross(z).normalized();
    Eigen::Matrix3d r;
    r.col(0) = x;
    r.col(1) = z.cross(x);
    r.col(2) = z;
    return Rigid3d(Eigen::Quaterniond(r), position);
  };
  Rig rig;
  rig.devices.push_back({"photo", DeviceKind::camera,
                         CameraModel(1280, 1024, {2400, 2400, 639.5, 511.5, -0.08, 0.12, 0.0002, -0.0001, 0}),
                         Rigid3d::identity(), {}, {}, {}});
  rig.devices.push_back({"range_camera", DeviceKind::camera,
                         CameraModel(1280, 1024, {2200, 2200, 641.0, 510.0, -0.1, 0.15, 0, 0, 0}),
                         toward_subject({-0.12, 0, 0}), {}, {}, {}});
  rig.devices.push_back({"range_projector", DeviceKind::projector,
                         CameraModel(1024, 768, {1900, 1900, 511.5, 700.0, 0.02, 0, 0, 0, 0}),
                         toward_subject({0.13, 0.02, 0}), {}, {}, {}});
  rig.provenance["source"] = "facecap demo example rig (not calibrated)";
  return rig;
}

std::vector<Stage> demo_stages() {
  return {
      {"write and re-read the rig file",
       [](const std::filesystem::path& out) {
         const auto path = out / "rig.yaml";
         write_rig_file(example_rig(), path);
         const Rig back = read_rig_file(path);
         return path.string() + " (" + std::to_string(back.devices.size()) + " devices; see facecap rig show)";
       }},
      {"calibrate the virtual rig from AprilTag board captures", {}},
      {"capture a session of the virtual subject (neutral, 11 base faces, visemes)", {}},
      {"build the base-face model", {}},
      {"write the expression contact sheet", {}},
      {"write the lip-sync video", {}},
  };
}

}  // namespace

void add_demo_command(CLI::App& root, Context& ctx) {
  CLI::App* demo = root.add_subcommand(
      "demo", "the whole job on the virtual rig: calibrate, capture, build, contact sheet, lip-sync video");
  auto out = std::make_shared<std::string>("demo-out");
  demo->add_option("--out", *out, "folder for everything the demo writes")->capture_default_str();
  demo->callback([&ctx, out] {
    ctx.action = [&ctx, out] {
      ensure_directory(*out);
      nlohmann::json stages = nlohmann::json::array();
      int missing = 0;
      for (const Stage& stage : demo_stages()) {
        if (!stage.run) {
          ++missing;
          spdlog::warn("not there yet: {}", stage.name);
          stages.push_back({{"stage", stage.name}, {"status", "not_available"}});
          continue;
        }
        spdlog::info("{} ...", stage.name);
        const std::string detail = stage.run(*out);
        stages.push_back({{"stage", stage.name}, {"status", "done"}, {"result", detail}});
      }
      ctx.report({{"out", *out}, {"stages", stages}, {"not_available", missing}}, [&](std::ostream& o) {
        o << "facecap demo wrote " << *out << "\n";
        for (const auto& s : stages) {
          o << (s["status"] == "done" ? "  done           " : "  not there yet  ") << s["stage"].get<std::string>();
          if (s.contains("result")) o << ": " << s["result"].get<std::string>();
          o << "\n";
        }
        if (missing > 0) o << missing << " stage(s) of the pipeline are not built yet; see the open issues.\n";
      });
      return 0;
    };
  });
}

}  // namespace facecap::app
