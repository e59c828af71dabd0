#include "facecap/fusion/build_report.h"

#include <cstdio>
#include <sstream>

namespace facecap::fusion {
using nlohmann::json;

namespace {

json take_json(const TakeBuildFigures& t) {
  return {{"take", t.take},
          {"attempt", t.attempt},
          {"landmarks", {{"operator_points", t.operator_landmarks}, {"file", t.landmark_file},
                         {"residual_px", t.landmark_residual_px}}},
          {"scan", {{"residual_mm", t.scan_residual_mm}, {"vertices", t.scan_vertices},
                    {"depth_coverage", t.depth_coverage}}},
          {"registration", {{"photo_from_scan_deg", t.photo_scan_motion_deg}, {"photo_from_scan_mm", t.photo_scan_motion_mm},
                            {"rigid_area_rms_mm", t.rigid_area_rms_mm}, {"rigid_area_inliers", t.rigid_area_inliers},
                            {"neutral_from_take", t.neutral_from_take}, {"neutral_from_take_deg", t.neutral_from_take_deg},
                            {"neutral_from_take_mm", t.neutral_from_take_mm}}},
          {"texture", {{"unseen_share", t.unseen_texture_share},
                       {"back_facing", t.unseen_by_reason[0]}, {"grazing", t.unseen_by_reason[1]},
                       {"off_image", t.unseen_by_reason[2]}, {"occluded", t.unseen_by_reason[3]}}}};
}

}  // namespace

json BuildReport::provenance() const {
  return {{"builder", "facecap build"},
          {"facecap_version", facecap_version},
          {"session", {{"path", session}, {"subject", subject}, {"manifest_sha256", session_manifest_sha256}}},
          {"rig", {{"source", rig_source}, {"path", rig_path}, {"sha256", rig_sha256}}},
          {"options", options}};
}

json BuildReport::to_json() const {
  json takes_json = json::array();
  for (const auto& t : takes) takes_json.push_back(take_json(t));
  json stages = json::array();
  for (const auto& [name, s] : stage_seconds) stages.push_back({{"stage", name}, {"seconds", s}});
  json out = {{"format", "facecap-build-report"}, {"version", 1}, {"provenance", provenance()}, {"takes", takes_json},
              {"skipped_takes", skipped_takes}, {"wrinkle_regions", wrinkle_regions}, {"stages", stages},
              {"seconds", seconds}};
  if (rig_source == "session calibration") out["provenance"]["rig"]["calibration_rms_px"] = rig_calibration_rms_px;
  return out;
}

std::string BuildReport::text() const {
  std::ostringstream out;
  char line[256];
  out << "take               landmarks px  scan mm  photo-scan deg/mm  to neutral deg/mm  rigid mm  unseen\n";
  for (const auto& t : takes) {
    std::snprintf(line, sizeof line, "%-18s %8.2f%s  %7.2f  %7.2f /%5.2f    %7.2f /%5.2f   %7.2f  %5.1f%%\n", t.take.c_str(),
                  t.landmark_residual_px, t.operator_landmarks > 0 ? "*" : " ", t.scan_residual_mm, t.photo_scan_motion_deg,
                  t.photo_scan_motion_mm, t.neutral_from_take_deg, t.neutral_from_take_mm, t.rigid_area_rms_mm,
                  100 * t.unseen_texture_share);
    out << line;
  }
  if (!skipped_takes.empty()) {
    out << "not built (not captured, or photo only):";
    for (const auto& s : skipped_takes) out << " " << s;
    out << "\n";
  }
  out << "stages:";
  for (const auto& [name, s] : stage_seconds) {
    std::snprintf(line, sizeof line, " %s %.1fs", name.c_str(), s);
    out << line;
  }
  std::snprintf(line, sizeof line, "; %d wrinkle regions; %.1f s in all\n", wrinkle_regions, seconds);
  out << line;
  return out.str();
}

}  // namespace facecap::fusion
