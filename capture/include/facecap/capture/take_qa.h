#pragma once
// QA of one take attempt, measured on its files before the operator moves on (docs/formats.md
// "Capture plan" gives each figure's meaning and unit and how it is measured). The face is the
// skin inside the outline of its 68 landmarks (fusion/landmarks.h: jaw line and brows), inset a
// little; on it: the photo's sharpness, clipped share and exposure; the share of it the range scan
// covers (the scan drawn into the photo through the rig, fusion/aligned_depth.h); and how far the
// head moved between the scan and the photo at the face's centre (fusion/photo_scan_motion.h).
// The figures are judged against the thresholds the take's plan sets (session/plan.h); a failure
// is a verdict for the operator, not an error.
//
// Cost per take (measured under load): about 0.4 s for the landmarks, 1 s in all at 320x256 and
// 10 s at 1280x1024, most of it the scan's decoding and the photo-scan motion.
// Threads: measure_take_qa may run on several threads at once (each call has its own detector,
// unless the caller gives one; the recorder's hook, take_qa_measure, keeps one for the session and
// runs on the recorder's thread).

#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "facecap/core/rig.h"
#include "facecap/fusion/aligned_depth.h"
#include "facecap/fusion/landmarks.h"
#include "facecap/fusion/photo_scan_motion.h"
#include "facecap/session/plan.h"
#include "facecap/structured_light/scanner.h"

namespace facecap::capture {

// The figures' names: the plan's threshold keys without _min / _max.
inline constexpr const char* kFaceSharpness = "face_sharpness";        // grey levels² (8-bit scale)
inline constexpr const char* kClippedShare = "clipped_share";          // 0..1
inline constexpr const char* kRangeCoverage = "range_coverage";        // 0..1
inline constexpr const char* kExposure = "exposure";                   // 0..1 of full scale
inline constexpr const char* kPhotoScanMotion = "photo_scan_motion";   // metres
// 1 when the landmark detector found a face in the photo, 0 when not (then no other figure is
// measured).
inline constexpr const char* kFaceFound = "face_found";

struct TakeQaOptions {
  fusion::LandmarkDetectorOptions landmarks;  // the face's outline (fusion/landmarks.h)
  // The face's pixels lie this share of its width inside the landmarks' outline (jaw and brows),
  // where the skin turns away from both cameras. 0.05: 22 px at 1280x1024, 5 px at 320x256.
  double face_inset = 0.05;
  structured_light::ScannerProfile scanner;  // how the raw scan is processed, as fusion reads a take
  fusion::AlignedDepthOptions depth;
  fusion::PhotoScanOptions motion;
  bool IsValid(std::string* error) const;
};

struct TakeQa {
  // Every figure measured, by name (above). A figure that could not be measured is absent.
  std::map<std::string, double> figures;
  // Why a figure is absent, by figure name ("the scan does not decode: ...").
  std::map<std::string, std::string> not_measured;
  // One line per threshold the take does not meet: "face sharpness 12.3 is below 20".
  std::vector<std::string> failures;

  bool passed() const { return failures.empty(); }
  // The figures, then "passed" or the failures, one per line.
  std::string report() const;
};

// Reads ATTEMPT_DIR/photo.png and, when there, ATTEMPT_DIR/scan/ (a raw scan folder), measures
// every figure it can and judges those the take's plan has thresholds for (PlanTake::qa, the
// plan's defaults merged in). A photo without a face, a scan that does not decode or a photo and
// scan that do not show one face are failures, not errors. Throws facecap::Error: usage (options),
// file_not_found (photo.png), malformed (an unreadable photo or scan folder), inconsistent (the
// rig lacks a device, or its sizes differ from the files').
TakeQa measure_take_qa(const std::filesystem::path& attempt_dir, const Rig& rig, const session::PlanTake& take,
                       const TakeQaOptions& options = {});
// The same with a detector the caller keeps (used from one thread at a time), so that a session's
// attempts share one loaded network.
TakeQa measure_take_qa(const std::filesystem::path& attempt_dir, const Rig& rig, const session::PlanTake& take,
                       const TakeQaOptions& options, fusion::LandmarkDetector& detector);

// The verdict on figures measured earlier (an attempt's journalled qa, CaptureSummary::qa) against
// the take's thresholds: what measure_take_qa judges, the reasons for absent figures aside.
TakeQa judge_take_qa(const std::map<std::string, double>& figures, const session::PlanTake& take);

// The take recorder's QA hook (take_recorder.h) for a session of `plan` on `rig`: measures each
// attempt's figures before it is committed. The function keeps copies of the rig and the plan.
std::function<std::map<std::string, double>(const std::filesystem::path&, const std::string&)> take_qa_measure(
    const Rig& rig, const session::Plan& plan, const TakeQaOptions& options = {});

}  // namespace facecap::capture
