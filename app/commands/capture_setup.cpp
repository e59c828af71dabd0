#include "capture_setup.h"

#include <filesystem>

#include "facecap/calib/board.h"
#include "facecap/capture/take_qa.h"
#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "facecap/core/rig.h"
#include "facecap/devices/uri.h"
#include "facecap/session/path_names.h"
#include "facecap/session/plan.h"
#include "facecap/session/session.h"
#include "facecap/session/session_layout.h"
#include "facecap/structured_light/scanner.h"

namespace facecap::app {
namespace {
namespace fs = std::filesystem;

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
  const bool replay = capture::is_session_replay_uri(a.camera);
  if (replay != capture::is_session_replay_uri(a.rangefinder) || (replay && a.camera != a.rangefinder))
    throw Error(ErrorKind::usage, "--camera / --rangefinder", "a session's replay is one replay://SESSION URI for both");
  std::error_code ec;
  if (replay && fs::equivalent(devices::parse_device_uri(a.camera).id, a.session, ec))
    throw Error(ErrorKind::usage, "--session", "is the session being replayed; capture into another folder");
  read_rig_file(a.rig);  // a rig that does not read fails before anything is recorded
}

OpenedRig open_rig(const CaptureArgs& a) {
  OpenedRig r;
  if (sim::is_sim_uri(a.camera)) {
    r.sim = std::make_unique<sim::SimCaptureRig>(a.camera, fs::path(a.session) / "ground_truth");
    write_rig_file(r.sim->rig().rig(), fs::path(a.session) / "ground_truth" / "rig.yaml");
    return r;
  }
  if (capture::is_session_replay_uri(a.camera)) {
    r.replay = std::make_unique<capture::SessionReplay>(a.camera);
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
  if (r.replay) return r.replay->sequence();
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
  if (rig.replay) {
    // The flow keeps one board and one sequence for both board captures: the start's.
    capture::SessionReplay* r = rig.replay.get();
    b.board = a.board.empty() ? r->board("calibration") : calib::read_board_file(a.board);
    b.sequence = r->board_sequence("calibration");
    b.hooks = [r](const std::string& name) { return &r->board_hooks(name); };
    return b;
  }
  if (a.board.empty()) throw Error(ErrorKind::usage, "--board", "the plan has board captures: give the board file");
  b.board = calib::read_board_file(a.board);
  b.sequence = take_sequence(rig);
  return b;
}

}  // namespace

void add_capture_options(CLI::App* cmd, CaptureArgs& a) {
  cmd->add_option("--plan", a.plan, "a plan file, or a shipped plan: default, quick, japanese_visemes")->capture_default_str();
  cmd->add_option("--rig", a.rig, "the rig file the session is recorded with")->required();
  cmd->add_option("--camera", a.camera, "the still camera's URI (facecap devices lists them)")->required();
  cmd->add_option("--rangefinder", a.rangefinder, "the range finder's URI (camera + projector)")->required();
  cmd->add_option("--session", a.session, "the session folder: created, or resumed when it exists")->required();
  cmd->add_option("--subject", a.subject, "the subject's id (required for a new session)");
  cmd->add_option("--operator", a.operator_name, "who runs the session");
  cmd->add_option("--consent", a.consent, "the subject's consent reference (the default plan requires one)");
  cmd->add_option("--board", a.board, "the board file held up for the plan's board captures (hardware)");
  cmd->add_option("--lang", a.lang, "the prompts' language: en or ja")->capture_default_str();
  cmd->add_option("--countdown", a.countdown, "seconds counted down before each photo")->capture_default_str();
  cmd->add_option("--exposure", a.exposure,
                  "the range camera's exposure for each take: fixed (as the camera is set) or auto (set from white "
                  "frames before every scan, for the face in front of it; recorded in the scan's sequence.json)")
      ->check(CLI::IsMember({"fixed", "auto"}))
      ->capture_default_str();
}

CaptureSetup set_up_capture(const CaptureArgs& a) {
  check_flags(a);
  CaptureSetup s;
  s.store = std::make_unique<session::SessionStore>(a.session, session_start(a));
  s.rig = open_rig(a);
  capture::PhotoAndScanOptions take_options;
  if (a.exposure == "auto") take_options.exposure_control.emplace();
  s.recorder = std::make_unique<capture::TakeRecorder>(*s.store, s.rig.devices(), take_sequence(s.rig), take_options,
                                                       s.rig.take_hooks());
  s.recorder->set_qa_measure(capture::take_qa_measure(read_rig_file(a.rig), s.store->session().plan));
  s.recorders.takes = s.recorder.get();
  const session::Plan& plan = s.store->session().plan;
  if (plan.board_start || plan.board_end) s.recorders.boards = board_recording(a, s.rig);
  s.options.language = a.lang;
  s.options.countdown_s = a.countdown;
  s.options.judge = [](const capture::CaptureSummary& c, const session::PlanTake& take) {
    return capture::judge_take_qa(c.qa, take).failures;
  };
  return s;
}

}  // namespace facecap::app
