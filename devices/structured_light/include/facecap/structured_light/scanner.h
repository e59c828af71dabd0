#pragma once
// The range finder as a lab uses it: the tuned profile (which patterns, which decoding and
// triangulation thresholds) and the pipeline from camera frames to a range scan. `facecap scan`,
// capture and fusion all scan through here, so each gets the same scanner from the same defaults.
//
// The defaults are the tuned ones (figures measured on the virtual face, sim://rig):
//  - 8 phase steps cancel the projector gamma's harmonics up to the 6th (4 steps leave the 3rd,
//    ~0.1 projector px of ripple at gamma 2.2); a 16-px period stays sharp through camera and
//    projector blur, and its Gray code needs to be right only to 4 px. Rows get phase too where the
//    period divides the projector height (not on the DLPC350's 1140 rows).
//  - A camera pixel spanning more than a quarter of the phase period sees the fringe washed out
//    (triangulate.h): rejecting those takes the depth RMS from 0.169 to 0.120 mm for 0.2 % of
//    coverage.
//  - Surface support of half the 7x7 neighbourhood (triangulate.h): 0.120 -> 0.102 mm for 0.7 % of
//    coverage.

#include <string>

#include "facecap/core/rig.h"
#include "facecap/devices/camera.h"
#include "facecap/devices/projector.h"
#include "facecap/structured_light/acquire.h"
#include "facecap/structured_light/decode.h"
#include "facecap/structured_light/scan_frames.h"
#include "facecap/structured_light/sequence.h"
#include "facecap/structured_light/triangulate.h"

namespace facecap::structured_light {

struct ScannerProfile {
  // The sequence a live range finder projects: Gray code for columns and rows, white and black,
  // then `phase_steps` phase steps (0: Gray code only) at `phase_period` projector px.
  int phase_steps = 8;
  int phase_period = 16;
  bool phase_rows = true;  // where the period divides the height
  DecodeOptions decode;
  TriangulationOptions triangulation = [] {
    TriangulationOptions t;
    t.min_support_fraction = 0.5;
    return t;
  }();
  // The fringe-compression limit as a fraction of the phase period; the scan turns it into
  // projector px from its own sequence's periods (0: off).
  double max_fringe_span_periods = 0.25;

  // True when usable; otherwise false and, when `error` is given, what is wrong (the decoding,
  // triangulation or sequence options, each named).
  bool IsValid(std::string* error) const;
  // The live sequence for a projector of this size. Throws facecap::Error (usage) naming the phase
  // options when they do not fit the projector.
  PatternSequence sequence_for(int projector_width, int projector_height) const;
};

struct ProcessedScan {
  DecodeSummary decode;
  RangeScan range;
};

// Decodes `frames` and triangulates them with the fringe limits of `profile` over `geometry`.
// Throws facecap::Error: decoding's errors naming `source` (usage, inconsistent, malformed when
// nothing decodes), and triangulation's.
ProcessedScan process_scan(const ScanFrames& frames, const RangeGeometry& geometry, const ScannerProfile& profile,
                           const std::string& source = "frames");
// The same with the geometry of a rig's range_camera and range_projector.
ProcessedScan process_scan(const ScanFrames& frames, const Rig& rig, const ScannerProfile& profile,
                           const std::string& source = "frames");

// Acquires the profile's sequence for the projector's size (software synchronisation,
// acquire_sequence), or over a pattern-sequence projector whose trigger drives the camera
// (acquire_sequence_triggered). Throws what those and sequence_for throw.
ScanFrames acquire_scan(devices::Camera& camera, devices::Projector& projector, const ScannerProfile& profile,
                        const AcquisitionOptions& acquisition = {});
ScanFrames acquire_scan_triggered(devices::Camera& camera, TriggeringProjector& projector, const ScannerProfile& profile,
                                  const AcquisitionOptions& acquisition = {});

// One whole scan: acquire_scan, then process_scan naming the camera.
struct Scan {
  ScanFrames frames;
  ProcessedScan processed;
};
Scan scan(devices::Camera& camera, devices::Projector& projector, const RangeGeometry& geometry,
          const ScannerProfile& profile = {}, const AcquisitionOptions& acquisition = {});

}  // namespace facecap::structured_light
