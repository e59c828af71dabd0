#include "facecap/capture/rig_drift.h"

#include <iomanip>
#include <sstream>

#include "facecap/calib/captures.h"
#include "facecap/calib/rig_inputs.h"
#include "facecap/core/error.h"
#include "facecap/session/session.h"

namespace facecap::capture {

namespace {

// What `facecap calib check` does with one folder: the captures' own board, every pose observed.
calib::RigCheckSummary check_folder(const Rig& rig, const std::filesystem::path& dir, const RigDriftOptions& options) {
  const calib::Captures captures = calib::read_captures(dir);
  const calib::BoardSpec board = calib::read_board_file(captures.board_file);
  const auto observed = calib::observe_poses(board, captures, options.projector_width, options.projector_height);
  std::vector<std::string> names;
  for (const calib::CapturePose& p : captures.poses) names.push_back(p.name);
  return calib::check_rig(board, rig, names, observed, options.check);
}

}  // namespace

bool RigDriftOptions::IsValid(std::string* error) const {
  std::string why;
  if (!check.IsValid(&why)) why = "check: " + why;
  else if (projector_width <= 0 || projector_height <= 0) why = "the projector size must be positive";
  if (error) *error = why;
  return why.empty();
}

std::string RigDrift::report() const {
  std::ostringstream out;
  out << std::setprecision(3);
  for (const RigDriftCheck& c : checks) {
    const calib::RigCheckSummary& s = c.summary;
    out << c.captures << ": " << (s.passed ? "passed" : "failed: " + s.failure) << " (";
    for (const calib::DeviceCheck& d : s.devices) out << d.name << " " << d.rms_px << " px, ";
    out << "range vs photo " << s.range_rms_mm << " mm RMS)\n";
  }
  out << (drifted ? "the rig file does not explain every board capture of the session\n"
                  : "the rig file explains the session's board captures\n");
  return out.str();
}

RigDrift check_rig_against_captures(const Rig& rig, const std::filesystem::path& session_dir,
                                    const RigDriftOptions& options) {
  if (std::string why; !options.IsValid(&why)) throw Error(ErrorKind::usage, "rig drift options", why);
  const session::Session session = session::read_session(session_dir);
  RigDrift drift;
  for (const char* name : {"calibration", "calibration_end"}) {
    const auto dir = session.calibration_dir(name);
    if (!dir) continue;
    drift.checks.push_back({name, check_folder(rig, *dir, options)});
    drift.drifted = drift.drifted || !drift.checks.back().summary.passed;
  }
  if (drift.checks.empty())
    throw Error(ErrorKind::file_not_found, session_dir.string(),
                "has no committed board captures (calibration/, calibration_end/) to check the rig against");
  return drift;
}

}  // namespace facecap::capture
