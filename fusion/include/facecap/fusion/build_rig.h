#pragma once
// The rig a session's build works with: the rig file the operator gives, or the rig solved from the
// session's own calibration captures (SESSION/calibration/, calib/rig_from_captures.h), checked
// against the devices the session recorded.

#include <filesystem>
#include <optional>
#include <string>

#include "facecap/core/rig.h"
#include "facecap/session/session.h"

namespace facecap::fusion {

struct BuildRig {
  Rig rig;
  std::string source;  // "file" (the --rig file) or "session calibration"
  std::string path;    // the rig file, or the session's calibration folder
  std::string sha256;  // of the rig file as given, or of the solved rig's text
  double calibration_rms_px = 0;  // the joint solve's RMS when solved here, else 0
};

// Throws facecap::Error: file_not_found (no rig file, or a session without calibration captures
// when no rig is given: the line says to give --rig), the rig file's and the calibration's own
// errors, check_failed (the calibration did not converge), inconsistent (the rig lacks a device
// of a standard rig, or its projector's size is not the one the session recorded).
BuildRig rig_for_build(const session::Session& session, const std::optional<std::filesystem::path>& rig_file);

}  // namespace facecap::fusion
