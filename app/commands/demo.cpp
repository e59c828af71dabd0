// facecap demo [--out DIR] [--size WxH] [--seed N]: the main job on the embedded default, stage by
// stage, each stage being the very command an operator would type (run in this process, so the
// demo exercises exactly the code paths of those commands). Stages whose code has not landed yet
// are listed as such, plainly, rather than faked.
#include <spdlog/spdlog.h>

#include <filesystem>
#include <iostream>
#include <sstream>

#include "../cli.h"
#include "facecap/core/error.h"
#include "facecap/core/file_io.h"

namespace facecap::app {
namespace {

struct DemoOptions {
  std::string out = "demo-out";
  std::string size = "640x512";
  int seed = 1;
};

struct Stage {
  std::string name;
  // The commands of the stage (without "facecap"), each run with --json; empty: not there yet.
  std::vector<std::vector<std::string>> commands;
};

std::vector<Stage> demo_stages(const DemoOptions& o) {
  const std::filesystem::path out(o.out);
  const std::string session = (out / "session").string();
  const std::string captures = (out / "session" / "calibration").string();
  const std::string rig = (out / "rig.yaml").string();
  const std::string seed = std::to_string(o.seed);
  const std::string truth_model = (out / "ground-truth-model").string();
  return {
      {"capture a session of the virtual subject (neutral, 11 base faces, visemes; with its calibration captures)",
       {{"sim", "session", "--out", session, "--size", o.size, "--seed", seed}}},
      {"verify the session on disk (manifest, takes, checksums)", {{"session", "check", session}}},
      {"calibrate the rig from the session's AprilTag board captures",
       {{"calib", "rig", "--board", (std::filesystem::path(captures) / "board.yaml").string(), "--captures", captures,
         "--out", rig, "--report", (out / "calibration-report").string()}}},
      {"show the calibrated rig", {{"rig", "show", rig}}},
      {"build the base-face model from the session (fusion)", {}},
      // Until fusion builds models from the session, the contact sheet is made from the model a
      // perfect fusion would build: the virtual subject's ground truth, written by the simulator.
      {"write the virtual rig's ground-truth base-face model (stands in for fusion's)",
       {{"sim", "model", "--out", truth_model, "--texture-size", "512", "--no-visemes", "--seed", seed}}},
      {"write the expression contact sheet, from the virtual rig's ground truth until fusion builds models from the session",
       {{"blend", "--model", truth_model, "--sheet", "--size", "192", "--out", (out / "contact-sheet.png").string()}}},
      {"write the lip-sync video (needs the model and visemes over time)", {}},
  };
}

// Runs one facecap command in this process with --json and returns its result object. Its stdout
// (the JSON) is captured; its human output and logs go to stderr as usual. A failing step throws
// facecap::Error with the step's own kind, so the demo exits as that command would have.
nlohmann::json run_step(std::vector<std::string> args) {
  args.insert(args.begin(), "facecap");
  args.push_back("--json");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  // The step's JSON result is captured from stdout; its own error line (std::cerr) too, since the
  // demo reports a failing step in its one line. Logs (spdlog) still reach stderr.
  std::ostringstream captured, captured_error;
  std::streambuf* saved_out = std::cout.rdbuf(captured.rdbuf());
  std::streambuf* saved_err = std::cerr.rdbuf(captured_error.rdbuf());
  int code = 0;
  try {
    code = run(static_cast<int>(args.size()), argv.data());
  } catch (...) {
    std::cout.rdbuf(saved_out);
    std::cerr.rdbuf(saved_err);
    throw;
  }
  std::cout.rdbuf(saved_out);
  std::cerr.rdbuf(saved_err);
  std::string command;
  for (std::size_t i = 1; i + 1 < args.size(); ++i) command += (i > 1 ? " " : "") + args[i];
  nlohmann::json result = nlohmann::json::parse(captured.str(), nullptr, false);
  if (code != 0) {
    // The step's JSON error names its kind, so the demo exits exactly as the step did.
    ErrorKind kind = ErrorKind::internal;
    std::string message = "failed";
    if (result.is_object() && result.contains("error")) {
      message = result["error"].value("message", message);
      kind = error_kind_from_string(result["error"].value("kind", "")).value_or(ErrorKind::internal);
    }
    throw Error(kind, "demo step 'facecap " + command + "'", message);
  }
  if (!result.is_object()) throw Error(ErrorKind::internal, "demo step 'facecap " + command + "'", "printed no JSON result");
  result.erase("ok");
  return result;
}

}  // namespace

void add_demo_command(CLI::App& root, Context& ctx) {
  CLI::App* demo = root.add_subcommand(
      "demo", "the whole job on the virtual rig: capture a session, calibrate, build, contact sheet, lip-sync video");
  auto o = std::make_shared<DemoOptions>();
  demo->add_option("--out", o->out, "folder for everything the demo writes")->capture_default_str();
  demo->add_option("--size", o->size, "the virtual cameras' size WxH (1280x1024 is the real rig's; smaller is faster)")
      ->capture_default_str();
  demo->add_option("--seed", o->seed, "the virtual rig's random seed")->capture_default_str();
  demo->callback([&ctx, o] {
    ctx.action = [&ctx, o] {
      ensure_directory(o->out);
      nlohmann::json stages = nlohmann::json::array();
      int missing = 0;
      for (const Stage& stage : demo_stages(*o)) {
        if (stage.commands.empty()) {
          ++missing;
          spdlog::warn("not there yet: {}", stage.name);
          stages.push_back({{"stage", stage.name}, {"status", "not_available"}});
          continue;
        }
        spdlog::info("{} ...", stage.name);
        nlohmann::json results = nlohmann::json::array();
        nlohmann::json commands = nlohmann::json::array();
        for (const auto& command : stage.commands) {
          std::string line = "facecap";
          for (const auto& a : command) line += " " + a;
          commands.push_back(line);
          results.push_back(run_step(command));
        }
        stages.push_back({{"stage", stage.name}, {"status", "done"}, {"commands", commands}, {"results", results}});
      }
      ctx.report({{"out", o->out}, {"stages", stages}, {"not_available", missing}}, [&](std::ostream& os) {
        os << "facecap demo wrote " << o->out << "\n";
        for (const auto& s : stages) {
          os << (s["status"] == "done" ? "  done           " : "  not there yet  ") << s["stage"].get<std::string>()
             << "\n";
          if (s.contains("commands"))
            for (const auto& c : s["commands"]) os << "                   $ " << c.get<std::string>() << "\n";
        }
        if (missing > 0) os << missing << " stage(s) of the pipeline are not built yet; see the open issues.\n";
      });
      return 0;
    };
  });
}

}  // namespace facecap::app
