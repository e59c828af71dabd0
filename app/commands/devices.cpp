// facecap devices: every device of every backend; facecap snap: one still frame.
#include <chrono>

#include "../cli.h"
#include "facecap/core/error.h"
#include "facecap/core/image_io.h"
#include "facecap/devices/backend.h"
#include "facecap/devices/recording.h"

namespace facecap::app {

void add_devices_command(CLI::App& root, Context& ctx) {
  CLI::App* cmd = root.add_subcommand(
      "devices",
      "list every camera, projector and range finder that every backend can see, with its URI\n"
      "(aravis://, v4l2://, libcamera://, sim://; replay://DIR recordings are named, not listed)");
  cmd->callback([&ctx] {
    ctx.action = [&ctx] {
      const auto found = devices::list_devices();
      nlohmann::json list = nlohmann::json::array();
      for (const auto& d : found) {
        list.push_back({{"uri", d.uri}, {"role", std::string(devices::to_string(d.role))}, {"description", d.description}});
      }
      nlohmann::json backends = nlohmann::json::array();
      for (const auto& s : devices::registered_schemes()) backends.push_back(s);
      ctx.report({{"devices", list}, {"backends", backends}}, [&](std::ostream& out) {
        if (found.empty()) out << "no devices found (backends: " << backends.size() << ")\n";
        for (const auto& d : found) out << d.uri << "  " << devices::to_string(d.role) << "  " << d.description << "\n";
      });
      return 0;
    };
  });
}

void add_snap_command(CLI::App& root, Context& ctx) {
  struct Args {
    std::string camera, out, pixel_format;
    double exposure_us = -1, gain_db = -1e9;
    int timeout_ms = 5000;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = root.add_subcommand("snap", "take one still frame from a camera and write it as an image");
  cmd->add_option("--camera", args->camera, "device URI, e.g. aravis://Aravis-Fake-GV01 or replay://DIR")->required();
  cmd->add_option("--out", args->out, "output image: .png (8/16-bit, lossless) or .tiff")->required();
  cmd->add_option("--exposure-us", args->exposure_us, "exposure time in microseconds (default: as the camera is)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--gain-db", args->gain_db, "analogue gain in dB (default: as the camera is)");
  cmd->add_option("--pixel-format", args->pixel_format, "mono8, mono16, rgb8, bgr8, yuyv, mjpeg, bayer_rg8, ...");
  cmd->add_option("--timeout-ms", args->timeout_ms, "give up (exit 4) when no complete frame comes within this time")
      ->check(CLI::PositiveNumber);
  cmd->callback([&ctx, args] {
    ctx.action = [&ctx, args] {
      auto camera = devices::open_camera(args->camera);
      if (!args->pixel_format.empty()) camera->set_pixel_format(devices::pixel_format_from_string(args->pixel_format));
      if (args->exposure_us > 0) camera->set_exposure_us(args->exposure_us);
      if (args->gain_db > -1e8) camera->set_gain_db(args->gain_db);
      const devices::Frame frame = camera->capture(std::chrono::milliseconds(args->timeout_ms));
      write_image(args->out, frame.image);
      nlohmann::json result = {{"camera", args->camera},
                               {"file", args->out},
                               {"width", frame.image.cols},
                               {"height", frame.image.rows},
                               {"channels", frame.image.channels()},
                               {"metadata", devices::to_json(frame.meta)}};
      ctx.report(result, [&](std::ostream& out) {
        out << args->out << ": " << frame.image.cols << "x" << frame.image.rows << " from " << args->camera
            << " (frame " << frame.meta.sequence << ", " << devices::to_string(frame.meta.pixel_format) << ")\n";
      });
      return 0;
    };
  });
}

}  // namespace facecap::app
