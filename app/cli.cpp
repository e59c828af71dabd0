#include "cli.h"

#include <unistd.h>

#include <csignal>
#include <glog/logging.h>
#include <iostream>
#include <opencv2/core/ocl.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <spdlog/spdlog.h>

#include "facecap/core/error.h"
#include "facecap/core/logging.h"
#include "facecap/core/progress.h"
#include "facecap/devices/hardware.h"
#include "facecap/structured_light/projector_backends.h"
#include "facecap/sim/backend.h"

namespace facecap::app {
namespace {

nlohmann::json error_json(ErrorKind kind, const std::string& message) {
  return {{"kind", std::string(to_string(kind))}, {"message", message}, {"exit_code", exit_code_for(kind)}};
}

// The one line every non-zero exit prints on stderr (and, with --json, the one object on stdout).
int fail(const Context& ctx, ErrorKind kind, const std::string& message) {
  std::cerr << "facecap: error: " << message << std::endl;
  if (ctx.json) {
    const nlohmann::json out = {{"ok", false}, {"error", error_json(kind, message)}};
    std::cout << out.dump(2) << std::endl;
  }
  return exit_code_for(kind);
}

bool wants_json(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::string_view(argv[i]) == "--json") return true;
  return false;
}

}  // namespace

void Context::report(const nlohmann::json& result, const std::function<void(std::ostream&)>& human) const {
  if (json) {
    nlohmann::json out = result;
    out["ok"] = true;
    std::cout << out.dump(2) << std::endl;
  } else {
    human(std::cout);
    std::cout.flush();
  }
}

int Context::report_failure(const nlohmann::json& result, const std::function<void(std::ostream&)>& human,
                            const Error& error) const {
  if (json) {
    nlohmann::json out = result;
    out["ok"] = false;
    out["error"] = error_json(error.kind(), error.what());
    std::cout << out.dump(2) << std::endl;
  } else {
    human(std::cout);
    std::cout.flush();
  }
  std::cerr << "facecap: error: " << error.what() << std::endl;
  return exit_code_for(error.kind());
}

int Context::finish(const CommandResult& result) const {
  const auto human = [&](std::ostream& out) { out << result.human; };
  if (result.failure) return report_failure(result.json, human, *result.failure);
  report(result.json, human);
  return 0;
}

void quiet_solver_logs() { FLAGS_minloglevel = google::GLOG_FATAL; }

int run(int argc, char** argv) {
  Context ctx;
  // Libraries must not talk on the terminal behind the error policy's back.
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  // facecap's image work runs on the CPU. OpenCV would otherwise load the OpenCL runtime the first
  // time a function that has an OpenCL path runs (the face cascade): a probe of the machine's
  // devices at every start, and a library whose thread-local storage LeakSanitizer cannot scan.
  cv::ocl::setUseOpenCL(false);
  // Under a file-size limit (ulimit -f) a write past it then fails with EFBIG and is reported like
  // a full disk (io, exit 3, one line) instead of the signal killing the process.
  std::signal(SIGXFSZ, SIG_IGN);

  // Backends are registered explicitly (devices/backend.h), once, before any command runs.
  devices::register_hardware_backends();             // aravis://, v4l2://, libcamera://, replay://
  structured_light::register_projector_backends();  // x11://, dlpc350://
  sim::register_sim_backend();                       // sim://rig

  CLI::App root{"facecap: calibrate a face-capture rig, capture sessions, build and blend base-face models", "facecap"};
  root.require_subcommand(1);
  root.fallthrough();
  root.set_version_flag("--version", std::string("facecap ") + FACECAP_VERSION);
  root.add_flag("--json", ctx.json, "print the result as one JSON object on stdout; human output goes to stderr");
  root.add_flag(
      "-v,--verbose", [&](std::int64_t n) { ctx.verbosity += static_cast<int>(n); }, "more log output (repeat for more)");
  root.add_flag(
      "-q,--quiet", [&](std::int64_t) { ctx.verbosity = -1; }, "errors only");

  add_rig_commands(root, ctx);
  add_demo_command(root, ctx);
  add_session_commands(root, ctx);
  add_devices_command(root, ctx);
  add_snap_command(root, ctx);
  add_blend_command(root, ctx);
  add_decode_command(root, ctx);
  add_scan_command(root, ctx);
  add_board_commands(root, ctx);
  add_calib_commands(root, ctx);
  add_landmarks_command(root, ctx);
  add_build_command(root, ctx);
  add_batch_commands(root, ctx);
  add_capture_command(root, ctx);
  add_console_command(root, ctx);
  add_speak_command(root, ctx);
  add_sim_commands(root, ctx);

  try {
    root.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return root.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return root.exit(e);
  } catch (const CLI::Success& e) {
    return root.exit(e);  // --version
  } catch (const CLI::ParseError& e) {
    ctx.json = wants_json(argc, argv);
    return fail(ctx, ErrorKind::usage, std::string(e.what()) + " (see facecap --help)");
  } catch (const Error& e) {
    ctx.json = wants_json(argc, argv);
    return fail(ctx, e.kind(), e.what());  // a validator that parses a file while reading flags
  }

  configure_logging(ctx.json ? std::min(ctx.verbosity, 0) : ctx.verbosity);
  if (isatty(STDERR_FILENO) && !ctx.json && ctx.verbosity >= 0) set_progress_style(ProgressStyle::bar);
  else if (ctx.verbosity > 0) set_progress_style(ProgressStyle::lines);
  else set_progress_style(ProgressStyle::none);

  if (!ctx.action) return fail(ctx, ErrorKind::usage, "no command given (see facecap --help)");
  try {
    return ctx.action();
  } catch (const Error& e) {
    return fail(ctx, e.kind(), e.what());
  } catch (const std::bad_alloc&) {
    return fail(ctx, ErrorKind::internal, "out of memory");
  } catch (const std::exception& e) {
    return fail(ctx, ErrorKind::internal, std::string("internal error (a bug in facecap): ") + e.what());
  } catch (...) {
    return fail(ctx, ErrorKind::internal, "internal error (a bug in facecap): unknown exception");
  }
}

}  // namespace facecap::app
