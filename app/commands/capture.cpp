// facecap capture: the operator's flow in the terminal (capture/capture_flow.h is the flow; this
// file is its terminal front end and the wiring of the devices, the session and the plan).
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>

#include "../cli.h"
#include "facecap/calib/board.h"
#include "facecap/capture/capture_flow.h"
#include "facecap/capture/take_qa.h"
#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "facecap/core/rig.h"
#include "facecap/session/path_names.h"
#include "facecap/session/plan.h"
#include "facecap/session/session.h"
#include "facecap/session/session_layout.h"
#include "facecap/sim/capture_rig.h"
#include "facecap/structured_light/replay.h"
#include "facecap/structured_light/scanner.h"

namespace facecap::app {
namespace {
namespace fs = std::filesystem;

struct CaptureArgs {
  std::string plan = "default", rig, camera, rangefinder, session, subject, operator_name, consent, board, lang = "en";
  bool yes = false;
  int countdown = 3;
  std::string exposure = "fixed";  // the range camera's, per take: fixed or auto
};

// One key from the terminal without waiting for Enter (the line's first character when stdin is
// not a terminal: a script or a test).
char read_key() {
  if (!isatty(STDIN_FILENO)) {
    std::string line;
    if (!std::getline(std::cin, line)) return 'q';
    return line.empty() ? '\n' : line.front();
  }
  termios saved{};
  tcgetattr(STDIN_FILENO, &saved);
  termios raw = saved;
  raw.c_lflag &= ~static_cast<tcflag_t>(ICANON | ECHO);
  raw.c_cc[VMIN] = 1;
  raw.c_cc[VTIME] = 0;
  tcsetattr(STDIN_FILENO, TCSANOW, &raw);
  char c = 'q';
  if (::read(STDIN_FILENO, &c, 1) != 1) c = 'q';
  tcsetattr(STDIN_FILENO, TCSANOW, &saved);
  return c;
}

// The terminal front end: everything it shows goes to stderr (stdout is the result's, docs/cli.md).
class TerminalFrontEnd final : public capture::CaptureFrontEnd {
 public:
  explicit TerminalFrontEnd(bool japanese) : ja_(japanese) {}

  void prompt(const session::PlanTake& take, const std::string& text, int attempt, int max_attempts) override {
    std::cerr << "\n== " << take.name << "  (" << (ja_ ? "試行 " : "attempt ") << attempt << "/" << max_attempts
              << ")\n   " << text << "\n";
  }
  void countdown(int seconds_left) override {
    std::cerr << "   " << seconds_left << "...\n";
    std::this_thread::sleep_for(std::chrono::seconds(1));
  }
  void recorded(const capture::AttemptOutcome& o) override {
    if (!o.recorded) {
      std::cerr << "   " << (ja_ ? "失敗: " : "failed: ") << o.error << "\n";
      return;
    }
    std::cerr << "   " << (ja_ ? "撮影しました" : "recorded") << ": photo " << o.capture.photo_size.width << "x"
              << o.capture.photo_size.height << ", " << o.capture.scan_frames << " scan frames\n";
    for (const auto& [name, value] : o.qa) std::cerr << "   QA " << name << " = " << value << "\n";
    for (const auto& failure : o.qa_failures) std::cerr << "   QA FAILED: " << failure << "\n";
    if (o.qa_failures.empty() && !o.qa.empty()) std::cerr << "   QA passed\n";
  }
  capture::TakeChoice choose(const capture::AttemptOutcome&, bool can_retake) override {
    for (;;) {
      std::cerr << (ja_ ? "   [a] 採用  " : "   [a]ccept  ") << (can_retake ? (ja_ ? "[r] 撮り直し  " : "[r]etake  ") : "")
                << (ja_ ? "[s] 飛ばす  [q] 終了 > " : "[s]kip  [q]uit > ") << std::flush;
      const char key = read_key();
      std::cerr << "\n";
      if (key == 'a' || key == '\n' || key == '\r') return capture::TakeChoice::accept;
      if (key == 'r' && can_retake) return capture::TakeChoice::retake;
      if (key == 's') return capture::TakeChoice::skip;
      if (key == 'q') return capture::TakeChoice::quit;
    }
  }
  void board_pose(const std::string& name, int pose, int poses) override {
    std::cerr << "\n== " << name << (ja_ ? ": ボードを姿勢 " : ": hold the board at pose ") << pose + 1 << "/" << poses
              << (ja_ ? " に構えてください\n" : " and keep it still\n");
  }
  void note(const std::string& line) override { std::cerr << "   " << line << "\n"; }

 private:
  bool ja_;
};

session::SessionStart session_start(const CaptureArgs& a) {
  session::SessionStart start;
  start.subject = a.subject;
  // A resumed session keeps its subject; naming it again is allowed, another one is refused.
  if (start.subject.empty() && fs::exists(fs::path(a.session) / session::kManifestFile))
    start.subject = session::read_session(a.session).manifest.subject;
  if (start.subject.empty()) throw Error(ErrorKind::usage, "--subject", "is required for a new session");
  session::require_path_safe_name(start.subject, "--subject");
  start.operator_name = a.operator_name.empty() ? "operator" : a.operator_name;
  session::require_path_safe_name(start.operator_name, "--operator");
  start.consent = a.consent;
  start.rig_file = a.rig;
  const bool builtin = !fs::exists(a.plan);
  start.plan_text = builtin ? session::builtin_plan_text(a.plan) : read_file(a.plan);
  start.plan_source = builtin ? "fixtures/plans/" + a.plan + ".yaml" : a.plan;
  session::parse_plan(start.plan_text, start.plan_source);  // a malformed plan fails before the session is made
  return start;
}

void check_flags(const CaptureArgs& a) {
  if (a.lang != "en" && a.lang != "ja") throw Error(ErrorKind::usage, "--lang", "must be en or ja");
  if (a.countdown < 0 || a.countdown > 60) throw Error(ErrorKind::usage, "--countdown", "must be 0..60 seconds");
  if (sim::is_sim_uri(a.camera) != sim::is_sim_uri(a.rangefinder) || (sim::is_sim_uri(a.camera) && a.camera != a.rangefinder))
    throw Error(ErrorKind::usage, "--camera / --rangefinder", "the virtual rig is one sim://rig URI for both");
  read_rig_file(a.rig);  // a rig that does not read fails before anything is recorded
}

// The devices: the virtual rig, with the virtual subject seated take by take, or the hardware.
struct OpenedRig {
  std::unique_ptr<sim::SimCaptureRig> sim;
  std::unique_ptr<devices::Camera> photo;
  devices::RangeFinderDevices range;
  capture::RigDevices devices() const {
    return sim ? sim->devices() : capture::RigDevices{photo.get(), range.camera.get(), range.projector.get()};
  }
};

OpenedRig open_rig(const CaptureArgs& a) {
  OpenedRig r;
  if (sim::is_sim_uri(a.camera)) {
    r.sim = std::make_unique<sim::SimCaptureRig>(a.camera, fs::path(a.session) / "ground_truth");
    write_rig_file(r.sim->rig().rig(), fs::path(a.session) / "ground_truth" / "rig.yaml");
    return r;
  }
  r.photo = devices::open_camera(a.camera);
  r.range = structured_light::open_scan_range_finder(a.rangefinder);
  if (!r.range.camera || !r.range.projector)
    throw Error(ErrorKind::device_not_found, a.rangefinder, "is not a camera + projector range finder");
  return r;
}

structured_light::PatternSequence take_sequence(const OpenedRig& r) {
  if (r.sim) return r.sim->sequence();
  const devices::ProjectorInfo p = r.range.projector->info();
  return structured_light::ScannerProfile{}.sequence_for(p.width, p.height);
}

// How the plan's board captures are recorded: the virtual rig's own board, staged pose by pose, or
// the board file the operator holds up.
capture::BoardRecording board_recording(const CaptureArgs& a, OpenedRig& rig) {
  capture::BoardRecording b;
  b.devices = rig.devices();
  if (rig.sim) {
    sim::SimCaptureRig* s = rig.sim.get();
    b.board = s->rig().options().board;
    b.sequence = s->rig().sequence();
    b.options.range_exposure_us = sim::kBoardScanExposure * sim::kSimCameraExposureUs;
    b.hooks = [s](const std::string& name) { return &s->board_hooks(name); };
    return b;
  }
  if (a.board.empty()) throw Error(ErrorKind::usage, "--board", "the plan has board captures: give the board file");
  b.board = calib::read_board_file(a.board);
  b.sequence = take_sequence(rig);
  return b;
}

nlohmann::json result_json(const CaptureArgs& a, const capture::CaptureFlowResult& r) {
  nlohmann::json attempts = nlohmann::json::array();
  for (const auto& o : r.attempts)
    attempts.push_back({{"take", o.take}, {"attempt", o.attempt}, {"recorded", o.recorded}, {"qa", o.qa},
                        {"qa_failures", o.qa_failures}, {"passed", o.passed()}});
  return {{"session", a.session}, {"attempts", attempts}, {"accepted", r.accepted}, {"skipped", r.skipped},
          {"failed_qa", r.failed_qa}, {"board_captures", r.board_captures}, {"quit", r.quit},
          {"remaining", r.remaining}, {"complete", r.complete()}};
}

std::string human_text(const CaptureArgs& a, const capture::CaptureFlowResult& r) {
  std::string out = a.session + ": " + std::to_string(r.accepted.size()) + " take(s) accepted";
  if (!r.skipped.empty()) out += ", " + std::to_string(r.skipped.size()) + " skipped";
  if (!r.failed_qa.empty()) out += ", " + std::to_string(r.failed_qa.size()) + " failed QA";
  if (r.remaining.empty()) return out + "; the session is complete\n";
  out += "; left:";
  for (const auto& t : r.remaining) out += " " + t;
  return out + " (run the same command to resume)\n";
}

CommandResult run_capture(const CaptureArgs& a) {
  check_flags(a);
  session::SessionStore store(a.session, session_start(a));
  OpenedRig rig = open_rig(a);
  capture::PhotoAndScanOptions take_options;
  if (a.exposure == "auto") take_options.exposure_control.emplace();
  capture::TakeRecorder recorder(store, rig.devices(), take_sequence(rig), take_options,
                                 rig.sim ? &rig.sim->take_hooks() : nullptr);
  recorder.set_qa_measure(capture::take_qa_measure(read_rig_file(a.rig), store.session().plan));
  capture::CaptureRecorders recorders{&recorder, std::nullopt};
  const session::Plan& plan = store.session().plan;
  if (plan.board_start || plan.board_end) recorders.boards = board_recording(a, rig);
  capture::CaptureFlowOptions options;
  options.language = a.lang;
  options.countdown_s = a.countdown;
  options.unattended = a.yes;
  options.judge = [](const capture::CaptureSummary& c, const session::PlanTake& take) {
    return capture::judge_take_qa(c.qa, take).failures;
  };
  TerminalFrontEnd front(a.lang == "ja");
  const capture::CaptureFlowResult r = capture::CaptureFlow(store, std::move(recorders), front, options).run();
  std::optional<Error> failure;
  if (!r.failed_qa.empty())
    failure = Error(ErrorKind::check_failed, a.session,
                    std::to_string(r.failed_qa.size()) + " take(s) failed QA in every attempt");
  return {result_json(a, r), human_text(a, r), failure};
}

}  // namespace

void add_capture_command(CLI::App& root, Context& ctx) {
  auto a = std::make_shared<CaptureArgs>();
  CLI::App* cmd = root.add_subcommand("capture", "capture a session: the operator's guided flow over the rig's devices");
  cmd->footer(
      "For each take of the plan: its prompt, a countdown, the photo and the range scan, QA, then one key:\n"
      "a (or Enter) accept, r retake, s skip, q quit. The plan's board captures are recorded at the start and\n"
      "the end. Run the same command again to resume where it stopped. --yes runs unattended: what passes QA is\n"
      "accepted, what fails is retaken up to the plan's limit, and a take that still fails makes the exit 1.\n"
      "The virtual rig is --camera sim://rig --rangefinder sim://rig (the same URI). Formats: docs/formats.md,\n"
      "\"Capture plan\" and \"Session directory\".");
  cmd->add_option("--plan", a->plan, "a plan file, or a shipped plan: default, quick, japanese_visemes")->capture_default_str();
  cmd->add_option("--rig", a->rig, "the rig file the session is recorded with")->required();
  cmd->add_option("--camera", a->camera, "the still camera's URI (facecap devices lists them)")->required();
  cmd->add_option("--rangefinder", a->rangefinder, "the range finder's URI (camera + projector)")->required();
  cmd->add_option("--session", a->session, "the session folder: created, or resumed when it exists")->required();
  cmd->add_option("--subject", a->subject, "the subject's id (required for a new session)");
  cmd->add_option("--operator", a->operator_name, "who runs the session");
  cmd->add_option("--consent", a->consent, "the subject's consent reference (the default plan requires one)");
  cmd->add_option("--board", a->board, "the board file held up for the plan's board captures (hardware)");
  cmd->add_option("--lang", a->lang, "the prompts' language: en or ja")->capture_default_str();
  cmd->add_option("--countdown", a->countdown, "seconds counted down before each photo")->capture_default_str();
  cmd->add_option("--exposure", a->exposure,
                  "the range camera's exposure for each take: fixed (as the camera is set) or auto (set from white "
                  "frames before every scan, for the face in front of it; recorded in the scan's sequence.json)")
      ->check(CLI::IsMember({"fixed", "auto"}))
      ->capture_default_str();
  cmd->add_flag("--yes", a->yes, "run unattended: accept what passes QA, retake what fails up to the plan's limit");
  cmd->callback([&ctx, a] { ctx.action = [&ctx, a] { return ctx.finish(run_capture(*a)); }; });
}

}  // namespace facecap::app
