#pragma once
// Whether the rig stayed as its rig file says through a session: the session's board captures at
// the start (calibration/) and at the end (calibration_end/) are each checked against the rig file
// by calib's rig check (calib/rig_check.h, what `facecap calib check` runs), with the check's own
// tolerances. A rig that passes at the start and fails at the end moved during the session (a
// knocked camera, a projector that sagged); one that fails at the start never matched the session.

#include <filesystem>
#include <string>
#include <vector>

#include "facecap/calib/rig_check.h"
#include "facecap/core/rig.h"

namespace facecap::capture {

struct RigDriftOptions {
  calib::RigCheckOptions check;  // the tolerances of `facecap calib check`
  // The projector's size where a pose's scan folder has no sequence.json (as `calib check`'s
  // --projector).
  int projector_width = 1024, projector_height = 768;
  bool IsValid(std::string* error) const;
};

// One folder of board captures against the rig file.
struct RigDriftCheck {
  std::string captures;  // "calibration" or "calibration_end"
  calib::RigCheckSummary summary;
};

struct RigDrift {
  std::vector<RigDriftCheck> checks;  // the session's committed board captures, start first
  bool drifted = false;               // a check failed: the rig file does not explain those captures
  // One line per check with its verdict (the rig check's failure), the devices' reprojection RMS
  // and the range-vs-photo RMS, then the session's verdict.
  std::string report() const;
};

// Checks `rig` against the board captures the session in `session_dir` has committed
// (calibration/, calibration_end/). Throws facecap::Error: usage (options), read_session's kinds,
// file_not_found (the session has no committed board captures), the captures' read and decode
// errors (naming the folder), inconsistent (the rig lacks a device).
RigDrift check_rig_against_captures(const Rig& rig, const std::filesystem::path& session_dir,
                                    const RigDriftOptions& options = {});

}  // namespace facecap::capture
