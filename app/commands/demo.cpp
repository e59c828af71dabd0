// facecap demo [--out DIR] [--size WxH] [--seed N]: the main job on the embedded default, stage by
// stage, each stage being the very command an operator would type: the demo calls the function
// that command runs (steps.h), so it exercises exactly that command's code. Stages whose code has
// not landed yet are listed as such, plainly, rather than faked.
#include <spdlog/spdlog.h>

#include <filesystem>
#include <functional>

#include "steps.h"
#include "facecap/core/error.h"
#include "facecap/core/file_io.h"

namespace facecap::app {
namespace {

struct DemoOptions {
  std::string out = "demo-out";
  std::string size = "640x512";
  int seed = 1;
};

// What the demo's face says.
constexpr const char* kSentence = "Hello. This face was built from what the virtual rig captured.";

struct Stage {
  std::string name;
  // The command of the stage as an operator types it (without "facecap"), and the function that
  // command runs; no run: not there yet.
  std::vector<std::string> command;
  std::function<CommandResult()> run;
};

std::vector<Stage> demo_stages(const DemoOptions& o) {
  const std::filesystem::path out(o.out);
  const std::string session = (out / "session").string();
  const std::string captures = (out / "session" / "calibration").string();
  const std::string rig = (out / "rig.yaml").string();
  const std::string seed = std::to_string(o.seed);
  const std::string model = (out / "model").string();
  const std::uint64_t seed_value = static_cast<std::uint64_t>(o.seed);
  CalibRigArgs calib;
  calib.board = (std::filesystem::path(captures) / "board.yaml").string();
  calib.captures = captures;
  calib.out = rig;
  calib.report = (out / "calibration-report").string();
  const std::string sheet = (out / "contact-sheet.png").string();
  const std::string video = (out / "speech.mp4").string();
  const std::string animation = (out / "speech.glb").string();
  BuildArgs build;
  build.session = session;
  build.out = model;
  build.rig = rig;
  build.debug = (out / "build-pictures").string();
  return {
      {"capture a session of the virtual subject (neutral, 11 base faces, visemes; with its calibration captures)",
       {"sim", "session", "--out", session, "--size", o.size, "--seed", seed},
       [=] { return sim_session_step(session, o.size, seed_value); }},
      {"verify the session on disk (manifest, journal, every attempt's checksums)",
       {"session", "check", session},
       [=] { return session_check_step(session); }},
      {"calibrate the rig from the session's AprilTag board captures",
       {"calib", "rig", "--board", calib.board, "--captures", captures, "--out", rig, "--report", calib.report},
       [=] { return calib_rig_step(calib); }},
      {"show the calibrated rig", {"rig", "show", rig}, [=] { return rig_show_step(rig); }},
      {"build the base-face model from the session (fusion: landmarks, registration, fitting, textures, parts, wrinkles)",
       {"build", "--session", session, "--out", model, "--rig", rig, "--debug", build.debug},
       [=] { return build_step(build); }},
      {"write the expression contact sheet of the built model (all four texture rules)",
       {"blend", "--model", model, "--sheet", "--size", "192", "--out", sheet},
       [=] { return blend_sheet_step(model, 192, sheet); }},
      {"write the lip-sync video and its glTF animation, spoken by espeak-ng",
       {"speak", "--model", model, "--text", kSentence, "--out", video, "--gltf", animation},
       [=] { return speak_text_step(model, kSentence, video, animation); }},
  };
}

// Runs one stage and returns its command's result. A failing stage throws facecap::Error with the
// command's own kind, so the demo exits as that command would have; its human output goes to
// stderr, as the command's would under --json.
nlohmann::json run_stage(const Stage& stage, const std::string& line) {
  const std::string subject = "demo step '" + line + "'";
  CommandResult result;
  try {
    result = stage.run();
  } catch (const Error& e) {
    throw Error(e.kind(), subject, e.what());
  }
  if (result.failure) throw Error(result.failure->kind(), subject, result.failure->what());
  return result.json;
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
        if (!stage.run) {
          ++missing;
          spdlog::warn("not there yet: {}", stage.name);
          stages.push_back({{"stage", stage.name}, {"status", "not_available"}});
          continue;
        }
        spdlog::info("{} ...", stage.name);
        nlohmann::json results = nlohmann::json::array();
        nlohmann::json commands = nlohmann::json::array();
        std::string line = "facecap";
        for (const auto& a : stage.command) line += " " + (a.find(' ') == std::string::npos ? a : "\"" + a + "\"");
        commands.push_back(line);
        results.push_back(run_stage(stage, line));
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
        if (missing > 0) os << missing << " stage(s) of the pipeline are not built yet (marked \"not there yet\" above).\n";
      });
      return 0;
    };
  });
}

}  // namespace facecap::app
