// facecap build --session DIR --out MODEL_DIR [--rig RIG.yaml] [--landmarks DIR] [--debug DIR]: a base-face
// model from a capture session (fusion/session_build.h), written as the model directory `blend`
// reads, with the build's report beside it (docs/formats.md, "Build report").
#include <filesystem>
#include <memory>

#include "../cli.h"
#include "steps.h"
#include "facecap/core/error.h"
#include "facecap/fusion/session_build.h"

namespace facecap::app {
namespace {
namespace fs = std::filesystem;

// Flags are checked before the session is read.
fusion::BuildOptions build_options(const BuildArgs& a) {
  if (!fs::is_directory(a.session)) throw Error(ErrorKind::file_not_found, a.session, "no such session folder");
  if (fs::exists(a.out) && !fs::is_directory(a.out))
    throw Error(ErrorKind::usage, "--out", "'" + a.out + "' is a file, not a folder");
  if (fs::exists(a.out) && fs::equivalent(a.out, a.session))
    throw Error(ErrorKind::usage, "--out", "the model cannot be written into the session folder");
  if (!a.landmarks.empty() && !fs::is_directory(a.landmarks))
    throw Error(ErrorKind::file_not_found, a.landmarks, "no such landmarks folder");
  fusion::BuildOptions o;
  if (!a.rig.empty()) o.rig_file = a.rig;
  if (!a.landmarks.empty()) o.landmarks_dir = a.landmarks;
  o.texture.texture_size = a.texture_size;
  o.facecap_version = FACECAP_VERSION;
  if (std::string why; !o.IsValid(&why)) throw Error(ErrorKind::usage, "--texture-size", why);
  return o;
}

}  // namespace

CommandResult build_step(const BuildArgs& a) {
  quiet_solver_logs();
  const fusion::BuildOptions options = build_options(a);
  const fusion::BuiltModel built = fusion::build_session_model(a.session, options);
  fusion::write_built_model(built, a.out);
  if (!a.debug.empty()) fusion::write_debug_pictures(built, a.debug);
  nlohmann::json result = built.report.to_json();
  result["out"] = a.out;
  result["debug"] = a.debug.empty() ? nlohmann::json() : nlohmann::json(a.debug);
  return {result, built.report.text() + "wrote " + a.out + "\n" + (a.debug.empty() ? "" : "wrote " + a.debug + "\n"),
          std::nullopt};
}

void add_build_command(CLI::App& root, Context& ctx) {
  auto args = std::make_shared<BuildArgs>();
  CLI::App* cmd = root.add_subcommand("build", "build a base-face model from a capture session");
  cmd->footer(
      "Every counted take becomes a face of one model: the standard wireframe fitted to its photo (landmarks\n"
      "from the detector, an operator's file over them), its depth from the range scan registered to the photo,\n"
      "its texture in the neutral's layout, all in the neutral's head pose; eyeballs, the mouth interior and the\n"
      "wrinkle regions beside them. Without --rig the rig is solved from the session's own calibration captures.\n"
      "Writes MODEL_DIR as `facecap blend` reads it, with rig.yaml and build.json (the --json result).\n"
      "Formats: docs/formats.md, \"Model directory\" and \"Build report\".");
  cmd->add_option("--session", args->session, "the session folder")->required();
  cmd->add_option("--out", args->out, "the model directory to write (created; files in it are replaced)")->required();
  cmd->add_option("--rig", args->rig, "the rig file (default: solved from the session's calibration captures)");
  cmd->add_option("--landmarks", args->landmarks,
                  "a folder of operators' landmark files, NAME.pts or NAME.json per take (over the session's edits)");
  cmd->add_option("--debug", args->debug,
                  "write the pictures an operator checks here: per take the fit over the photo and the registered depth, "
                  "and the textures side by side");
  cmd->add_option("--texture-size", args->texture_size, "side of the square textures (default 1024)");
  cmd->callback([&ctx, args] { ctx.action = [&ctx, args] { return ctx.finish(build_step(*args)); }; });
}

}  // namespace facecap::app
