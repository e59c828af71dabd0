// facecap build --session DIR --out MODEL_DIR [--rig RIG.yaml] [--landmarks DIR] [--debug DIR]
// [--stage neutral|take|assemble [--take NAME]] [--list-stages]: a base-face model from a capture
// session (fusion/session_build.h), written as the model directory `blend` reads, with the build's
// report beside it (docs/formats.md, "Build report") and each stage's result under MODEL_DIR/stages
// ("Build stages").
#include <filesystem>
#include <memory>

#include "../cli.h"
#include "steps.h"
#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "facecap/fusion/build_stage_dir.h"
#include "facecap/fusion/session_build.h"

namespace facecap::app {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

void check_stage_flags(const BuildArgs& a) {
  if (!a.take.empty() && a.stage != "take") throw Error(ErrorKind::usage, "--take", "is for --stage take only");
  if (a.stage == "take" && a.take.empty()) throw Error(ErrorKind::usage, "--stage take", "needs --take NAME");
  if (!a.debug.empty() && (a.stage == "neutral" || a.stage == "take"))
    throw Error(ErrorKind::usage, "--debug", "is for the whole build or --stage assemble");
  if (a.list_stages && !a.stage.empty()) throw Error(ErrorKind::usage, "--list-stages", "cannot be given with --stage");
}

// Flags are checked before the session is read.
fusion::BuildOptions build_options(const BuildArgs& a) {
  check_stage_flags(a);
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

CommandResult list_stages_step(const BuildArgs& a) {
  if (!fs::is_directory(a.session)) throw Error(ErrorKind::file_not_found, a.session, "no such session folder");
  const fusion::BuildStageGraph graph = fusion::list_build_stages(a.session);
  return {graph.to_json(), graph.text(), std::nullopt};
}

CommandResult one_stage_step(const BuildArgs& a, const fusion::BuildOptions& options) {
  fusion::StageRun run;
  if (a.stage == "neutral") run = fusion::run_neutral_stage(a.session, a.out, options);
  else if (a.stage == "take") run = fusion::run_take_stage(a.session, a.out, options, a.take);
  else run = fusion::run_assemble_stage(a.session, a.out, options);
  if (!a.debug.empty()) fusion::write_debug_pictures(a.out, a.debug);
  json result = run.to_json();
  result["out"] = a.out;
  const std::string name = run.stage + (run.take.empty() ? "" : " " + run.take);
  return {result, name + ": " + std::string(fusion::to_string(run.state)) + " (" + a.out + ")\n", std::nullopt};
}

CommandResult whole_build_step(const BuildArgs& a, const fusion::BuildOptions& options) {
  const fusion::SessionBuild build = fusion::build_session(a.session, a.out, options);
  if (!a.debug.empty()) fusion::write_debug_pictures(a.out, a.debug);
  json result = json::parse(read_file(fs::path(a.out) / "build.json"));
  const std::string state = build.up_to_date() ? "up_to_date" : "built";
  result["state"] = state;
  result["stage_states"] = json::array();
  for (const fusion::StageRun& s : build.stages) result["stage_states"].push_back(s.to_json());
  result["out"] = a.out;
  result["debug"] = a.debug.empty() ? json() : json(a.debug);
  std::string human;
  for (const fusion::StageRun& s : build.stages)
    human += s.stage + (s.take.empty() ? "" : " " + s.take) + ": " + std::string(fusion::to_string(s.state)) + "\n";
  human += build.up_to_date() ? "up to date: " + a.out + "\n" : "wrote " + a.out + "\n";
  if (!a.debug.empty()) human += "wrote " + a.debug + "\n";
  return {result, human, std::nullopt};
}

}  // namespace

CommandResult build_step(const BuildArgs& a) {
  quiet_solver_logs();
  if (a.list_stages) {
    check_stage_flags(a);
    return list_stages_step(a);
  }
  const fusion::BuildOptions options = build_options(a);
  return a.stage.empty() ? whole_build_step(a, options) : one_stage_step(a, options);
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
      "The build runs as stages (the neutral, each other take against it, the assembly), each kept under\n"
      "MODEL_DIR/stages/ with its inputs' checksums: a rerun redoes only what changed or failed. --stage runs one\n"
      "of them (in separate processes, on separate machines over a shared folder); --list-stages lists them.\n"
      "Formats: docs/formats.md, \"Model directory\", \"Build report\" and \"Build stages\".");
  cmd->add_option("--session", args->session, "the session folder")->required();
  cmd->add_option("--out", args->out, "the model directory to write (created; files in it are replaced)")->required();
  cmd->add_option("--rig", args->rig, "the rig file (default: solved from the session's calibration captures)");
  cmd->add_option("--landmarks", args->landmarks,
                  "a folder of operators' landmark files, NAME.pts or NAME.json per take (over the session's edits)");
  cmd->add_option("--debug", args->debug,
                  "write the pictures an operator checks here: per take the fit over the photo and the registered depth, "
                  "and the textures side by side (the whole build, or --stage assemble)");
  cmd->add_option("--texture-size", args->texture_size, "side of the square textures (default 1024)");
  cmd->add_option("--stage", args->stage,
                  "run one stage: neutral, take (with --take) or assemble; each is skipped when its result is up to date")
      ->check(CLI::IsMember({"neutral", "take", "assemble"}));
  cmd->add_option("--take", args->take, "the take of --stage take (a counted take other than the neutral, with a scan)");
  cmd->add_flag("--list-stages", args->list_stages,
                "print the stages of the session's build (the neutral, the takes in plan order, assemble) and exit");
  cmd->callback([&ctx, args] { ctx.action = [&ctx, args] { return ctx.finish(build_step(*args)); }; });
}

}  // namespace facecap::app
