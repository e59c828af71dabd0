#pragma once
// What a session's build reports (docs/formats.md, "Build report"): per take the figures an
// operator judges it by, per stage the time it took, and where the model came from. `facecap build
// --json` prints it and MODEL_DIR/build.json keeps it.

#include <array>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace facecap::fusion {

struct TakeBuildFigures {
  std::string take;
  int attempt = 0;                     // the counted attempt's number
  int operator_landmarks = 0;          // points an operator's file gave (the rest: the detector)
  std::string landmark_file;           // that file, or empty
  double landmark_residual_px = 0;     // the fit's inner-landmark reprojection RMS
  double scan_residual_mm = 0;         // the fit's point-to-plane RMS over the vertices on the scan
  int scan_vertices = 0;               // of the wireframe's vertices
  double photo_scan_motion_deg = 0, photo_scan_motion_mm = 0;  // the head between photo and scan
  double rigid_area_rms_mm = 0;        // the take-to-neutral alignment's residual (0 for the neutral)
  double rigid_area_inliers = 0;       // its inlier share (1 for the neutral)
  std::array<double, 16> neutral_from_take{};  // row-major 4x4, metres
  double neutral_from_take_deg = 0, neutral_from_take_mm = 0;
  double unseen_texture_share = 0;     // of the layout's texels, those the photo does not show
  // ... by why (texture_bake.h's TexelState): back_facing, grazing, off_image, occluded
  std::array<double, 4> unseen_by_reason{};
  double depth_coverage = 0;           // share of the photo's pixels with registered depth
};

struct BuildReport {
  std::string session;                 // the session folder
  std::string subject;
  std::string session_manifest_sha256;
  std::string rig_source, rig_path, rig_sha256;
  double rig_calibration_rms_px = 0;   // when the rig was solved from the session's captures
  std::string facecap_version;
  nlohmann::json options = nlohmann::json::object();
  std::vector<TakeBuildFigures> takes;       // the neutral first, then the plan's order
  std::vector<std::string> skipped_takes;    // the plan's takes without a counted attempt
  std::vector<std::pair<std::string, double>> stage_seconds;  // in the order the stages ran
  double seconds = 0;
  int wrinkle_regions = 0;

  // The report as build.json holds it.
  nlohmann::json to_json() const;
  // The model's provenance (model.json "provenance"): session, rig, program, options.
  nlohmann::json provenance() const;
  // A few lines per take, for the terminal.
  std::string text() const;
};

}  // namespace facecap::fusion
