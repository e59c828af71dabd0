// facecap calib camera|rig|check: calibration commands (wiring only; the work is in calib/).
#include <chrono>
#include <ctime>
#include <iostream>
#include <sstream>
#include <spdlog/spdlog.h>

#include "../cli.h"
#include "facecap/calib/board.h"
#include "facecap/calib/camera_calibration.h"
#include "facecap/calib/views.h"
#include "facecap/core/error.h"
#include "facecap/core/rig.h"

namespace facecap::app {
namespace {

const char* const kParamNames[] = {"fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3"};

std::string utc_now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

nlohmann::json params_json(const CameraModel::Params& p) {
  nlohmann::json j;
  for (int i = 0; i < CameraModel::kNumParams; ++i) j[kParamNames[i]] = p[static_cast<size_t>(i)];
  return j;
}

nlohmann::json summary_json(const calib::CameraCalibrationSummary& s) {
  nlohmann::json j = {{"image_width", s.model.width()},
                      {"image_height", s.model.height()},
                      {"intrinsics", params_json(s.model.params())},
                      {"stddev", params_json(s.stddev)},
                      {"rms_px", s.rms_px},
                      {"corners", s.corners},
                      {"views", nlohmann::json::array()},
                      {"views_left_out", s.views_left_out},
                      {"outliers", nlohmann::json::array()}};
  for (const auto& v : s.views)
    j["views"].push_back({{"name", v.name}, {"corners", v.corners}, {"outliers", v.outliers}, {"rms_px", v.rms_px},
                          {"verdict", v.verdict}});
  for (const auto& o : s.outliers)
    j["outliers"].push_back({{"view", o.view}, {"corner", o.corner_id}, {"residual_px", o.residual_px}});
  if (s.cross_validation.done)
    j["cross_validation"] = {{"rms_difference_px", s.cross_validation.rms_difference_px},
                             {"max_difference_px", s.cross_validation.max_difference_px},
                             {"half_a", params_json(s.cross_validation.half_a)},
                             {"half_b", params_json(s.cross_validation.half_b)}};
  return j;
}

// The rig file to update: the existing one at `path` if there is one (its other devices are
// kept), else an empty rig.
Rig rig_to_update(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) return read_rig_file(path);
  return Rig{};
}

void add_camera_command(CLI::App& group, Context& ctx) {
  CLI::App* cmd = group.add_subcommand(
      "camera",
      "intrinsics of one camera from photos of a board: pinhole + k1 k2 p1 p2 k3 solved with Ceres (robust loss, "
      "outliers rejected), standard deviations, per-view RMS, cross-validation on halves. Writes (or updates the "
      "named device of) RIG.yaml");
  struct Args {
    std::string board, out, name = "photo";
    std::vector<std::string> inputs;
    std::vector<std::string> fix;
    bool skip_missing = false;
    int min_corners = 8;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--board", args->board, "the board file (BOARD.yaml)")->required();
  cmd->add_option("--out", args->out, "the rig file to write; an existing one keeps its other devices")->required();
  cmd->add_option("--name", args->name, "device name in the rig file (default photo)");
  cmd->add_option("--fix", args->fix, "hold parameters at their initial value: any of k1,k2,p1,p2,k3 (0) or cx,cy")
      ->delimiter(',');
  cmd->add_option("--min-corners", args->min_corners, "corners a view needs to be used (default 8)")
      ->check(CLI::Range(4, 100000));
  cmd->add_flag("--skip-missing", args->skip_missing,
                "leave out images where the board is not found instead of failing (exit 3)");
  cmd->add_option("IMAGE_OR_DIR", args->inputs, "board photos, or folders of them")->required();
  cmd->callback([&ctx, args] {
    ctx.action = [&ctx, args] {
      const calib::BoardSpec spec = calib::read_board_file(args->board);
      calib::CameraCalibrationOptions options;
      options.min_corners_per_view = args->min_corners;
      for (const std::string& f : args->fix) {
        bool known = false;
        for (int i = 2; i < CameraModel::kNumParams; ++i)
          if (f == kParamNames[i]) options.fixed[static_cast<size_t>(i)] = known = true;
        if (!known) throw Error(ErrorKind::usage, "--fix", "'" + f + "' is not one of cx, cy, k1, k2, p1, p2, k3");
      }
      const auto images = calib::collect_images(args->inputs);
      const calib::DetectedViews detected = calib::detect_views(spec, images);
      std::vector<calib::CalibrationView> views;
      for (const auto& v : detected.views) {
        if (static_cast<int>(v.observation.size()) < options.min_corners_per_view) {
          if (!args->skip_missing)
            throw Error(ErrorKind::malformed, v.name,
                        "the board of " + args->board + " is not found (" + std::to_string(v.observation.size()) +
                            " corners, " + std::to_string(options.min_corners_per_view) +
                            " needed; --skip-missing leaves such images out)");
          spdlog::warn("{}: board not found, left out", v.name);
          continue;
        }
        views.push_back(v);
      }
      const calib::CameraCalibrationSummary s =
          calib::calibrate_camera(spec, views, detected.width, detected.height, options);
      if (!s.usable) throw Error(ErrorKind::malformed, args->inputs.front(), "calibration failed: " + s.message);

      Rig rig = rig_to_update(args->out);
      RigDevice* device = nullptr;
      for (RigDevice& d : rig.devices)
        if (d.name == args->name) device = &d;
      if (!device) {
        rig.devices.push_back({});
        device = &rig.devices.back();
        device->name = args->name;
      }
      device->kind = DeviceKind::camera;
      device->model = s.model;
      device->params_stddev = s.stddev;
      device->rms_reprojection_px = s.rms_px;
      rig.provenance["solved_at"] = utc_now();
      rig.provenance["solved_by"] = "facecap calib camera (" + args->name + ", " + std::to_string(s.views.size()) +
                                    " views of " + args->board + ")";
      write_rig_file(rig, args->out);

      nlohmann::json result = summary_json(s);
      result["out"] = args->out;
      result["device"] = args->name;
      ctx.report(result, [&](std::ostream& out) { out << s.FullReport() << "wrote " << args->out << "\n"; });
      return 0;
    };
  });
}

}  // namespace

void add_calib_commands(CLI::App& root, Context& ctx) {
  CLI::App* group = root.add_subcommand("calib", "calibrate cameras, the projector and the whole rig");
  group->require_subcommand(1);
  add_camera_command(*group, ctx);
}

}  // namespace facecap::app
