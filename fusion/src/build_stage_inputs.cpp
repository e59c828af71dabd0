#include "facecap/fusion/build_stage_inputs.h"

#include "facecap/blend/expressions.h"
#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "facecap/fusion/build_stage_dir.h"
#include "facecap/fusion/take_landmarks.h"
#include "facecap/session/file_digest.h"
#include "facecap/session/session_layout.h"

namespace facecap::fusion {
using nlohmann::json;

namespace {

json digests_json(const std::vector<session::FileDigest>& files) {
  json out = json::object();
  for (const session::FileDigest& f : files) out[f.path] = f.sha256;
  return out;
}

// The counted attempt's files as the journal sums them, each checked against the file on disk: a
// file changed since the capture is bad data, not an input to build from.
json take_files(const session::Session& s, const std::string& take) {
  const session::AttemptRecord* attempt = s.counted(take);
  if (!attempt) throw Error(ErrorKind::inconsistent, "take " + take, "has no counted attempt");
  for (const session::FileDigest& f : attempt->files)
    if (session::digest_file(s.dir, f.path).sha256 != f.sha256)
      throw Error(ErrorKind::inconsistent, "take " + take,
                  f.path + " does not match its checksum in the session's journal (changed or damaged since the capture)");
  return digests_json(attempt->files);
}

json landmark_file(const session::Session& s, const std::string& take, const BuildOptions& options) {
  const std::optional<TakeLandmarkFile> file = take_landmark_overrides(s, take, options.landmarks_dir);
  if (!file) return nullptr;
  return {{"path", file->path.string()}, {"sha256", file_sha256(file->path)}};
}

json rig_inputs(const session::Session& s, const BuildOptions& options) {
  if (options.rig_file) return {{"file", options.rig_file->string()}, {"sha256", file_sha256(*options.rig_file)}};
  for (const session::CalibrationRecord& c : s.calibrations)
    if (c.name == "calibration") return {{"calibration", digests_json(c.files)}};
  return nullptr;  // the stage itself says the rig is missing
}

// The options and the program. A take's stage leaves out the landmarks folder: the take's own file
// in it is an input of its own, so a file added for one take redoes only that take.
json options_json(const BuildOptions& options, bool with_landmarks_dir = true) {
  json o = options.to_json();
  if (!with_landmarks_dir) o.erase("landmarks_dir");
  return {{"options", o}, {"facecap_version", options.facecap_version}};
}

}  // namespace

json neutral_stage_inputs(const session::Session& s, const BuildOptions& options) {
  const std::string take(blend::kNeutral);
  return {{"take", take}, {"files", take_files(s, take)}, {"landmarks", landmark_file(s, take, options)},
          {"rig", rig_inputs(s, options)}, {"build", options_json(options, false)}};
}

json take_stage_inputs(const session::Session& s, const std::string& take, const BuildOptions& options,
                       const std::string& neutral_record_sha256) {
  return {{"take", take}, {"files", take_files(s, take)}, {"landmarks", landmark_file(s, take, options)},
          {"neutral", neutral_record_sha256}, {"build", options_json(options, false)}};
}

json assemble_stage_inputs(const session::Session& s, const BuildStageGraph& graph, const BuildOptions& options,
                           const json& record_sums) {
  return {{"session_manifest", file_sha256(s.dir / session::kManifestFile)}, {"graph", graph.to_json()},
          {"stages", record_sums}, {"build", options_json(options)}};
}

}  // namespace facecap::fusion
