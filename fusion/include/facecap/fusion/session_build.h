#pragma once
// A base-face model built from a capture session (docs/cli.md, `facecap build`): the stages that
// turn every counted take's photo and range scan into one face of the model, in this order:
//   rig        the given rig file, or the rig solved from the session's calibration (build_rig.h)
//   read       each take's photo and its scan decoded with the rig (take_capture.h)
//   landmarks  the detector's 68 points, an operator's file over them (landmarks.h, take_landmarks.h)
//   register   each scan into its photo, each take into the neutral's head pose (registration.h)
//   fit        the standard wireframe on each take, the neutral first (fitting.h)
//   texture    each photo into the wireframe's layout, filled from the neutral (texture_bake.h)
//   parts      the eyeballs and the mouth interior (eyes_and_mouth.h)
//   wrinkles   the regions where the base faces' textures show lines (wrinkle_regions.h)
// Every face of the model stands in the neutral's head pose, in the rig frame (the photo camera's
// frame at the neutral photo's instant). Progress goes through core/progress.h, one step per take
// and stage.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "facecap/blend/model.h"
#include "facecap/core/rig.h"
#include "facecap/fusion/build_report.h"
#include "facecap/fusion/eyes_and_mouth.h"
#include "facecap/fusion/fitting.h"
#include "facecap/fusion/landmarks.h"
#include "facecap/fusion/registration.h"
#include "facecap/fusion/texture_bake.h"
#include "facecap/fusion/wrinkle_regions.h"

namespace facecap::fusion {

struct BuildOptions {
  std::optional<std::filesystem::path> rig_file;       // else the session's own calibration
  std::optional<std::filesystem::path> landmarks_dir;  // operators' landmark files, NAME.pts / NAME.json
  RegistrationOptions registration;
  FitOptions fitting;
  TextureBakeOptions texture;     // texture_size: 1024 by default
  EyesAndMouthOptions parts;
  WrinkleFinderOptions wrinkles;  // its mask and area names are the build's own
  std::string facecap_version;    // recorded in the provenance
  bool IsValid(std::string* error) const;
  // The options a provenance records: what differs between builds of one session.
  nlohmann::json to_json() const;
};

// One take as the build saw it, kept for the report and the debug pictures.
struct BuiltTake {
  std::string name;
  cv::Mat photo;                    // 8-bit BGR
  FaceLandmarks landmarks;
  TakeRegistration registration;
  FitResult fit;                    // in the take's own photo camera frame
  BakedTexture texture;
};

struct BuiltModel {
  blend::Model model;
  Rig rig;
  BuildReport report;
  std::vector<BuiltTake> takes;     // the neutral first
};

// Builds the model of the session in `session_dir` (docs/formats.md, "Session directory").
// Throws facecap::Error naming the take, one line: usage (options), file_not_found (no session, no
// rig), inconsistent (no counted neutral, photos of other sizes than the rig's, a rig that does
// not match the session's devices), malformed (no face found in a photo: the line says to give a
// landmarks file; a landmarks file without 68 points), and the errors of the stages.
BuiltModel build_session_model(const std::filesystem::path& session_dir, const BuildOptions& options);

// Writes the model directory (blend::write_model_dir), its rig.yaml and build.json (the report).
void write_built_model(const BuiltModel& built, const std::filesystem::path& out_dir);

// Writes the pictures an operator checks into `debug_dir` (docs/formats.md, "Build debug
// pictures"): per take NAME_fit.png (the fitted wireframe and the landmarks over the photo) and
// NAME_depth.png (the registered depth), and textures.png (the normalised textures side by side).
void write_debug_pictures(const BuiltModel& built, const std::filesystem::path& debug_dir);

}  // namespace facecap::fusion
