#pragma once
// Where an operator's correction of a take's landmarks comes from in a build: the take's file in
// `--landmarks DIR` (DIR/NAME.pts or DIR/NAME.json), else the session's latest edit of the take
// named landmarks.pts or landmarks.json (docs/formats.md, "Session directory"), else none; the
// file overrides the detector point by point (landmarks.h).

#include <filesystem>
#include <optional>
#include <string>

#include "facecap/fusion/landmark_files.h"
#include "facecap/session/session.h"

namespace facecap::fusion {

struct TakeLandmarkFile {
  std::filesystem::path path;
  std::string origin;  // "--landmarks" or "session edit"
  LandmarkOverrides points;
};

// Throws facecap::Error naming the take (one line, with the file): malformed (not 68 points,
// garbage), unsupported_version, inconsistent (both NAME.pts and NAME.json in DIR).
std::optional<TakeLandmarkFile> take_landmark_overrides(const session::Session& session, const std::string& take,
                                                        const std::optional<std::filesystem::path>& landmarks_dir);

}  // namespace facecap::fusion
