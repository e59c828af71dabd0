#pragma once
// Records calibration poses through the devices, as a session's takes are recorded
// (take_recorder.h): for each pose of the board the still camera's photo and the range finder's
// pattern sequence (photo_and_scan.h), written into the pose's folder of the calibration captures
// and then committed to them (calibration_captures.h). The same code records from hardware, from
// the virtual rig (sim://rig) and from recorded captures (replay://).
//
// Hooks (CaptureHooks) let the caller act at the pose's instants: ask the operator to hold the
// board at the next pose and keep it still for the scan, stage the virtual board, write ground
// truth once the pose is safe. The board's white paper clips at an exposure that suits skin, so
// a rig records it with PhotoAndScanOptions::range_exposure_us lowered.
//
// Threads: everything, the devices' calls and the hooks included, runs on the calling thread;
// recorders on their own devices and threads may share one writer. Ownership: the recorder does
// not take ownership of the writer, the devices or the hooks; each must outlive it.

#include "facecap/capture/calibration_captures.h"
#include "facecap/capture/photo_and_scan.h"
#include "facecap/structured_light/sequence.h"

namespace facecap::capture {

class CalibrationRecorder {
 public:
  // `sequence` is what the range finder projects at every pose; it must be of the projector's
  // size. Throws facecap::Error: usage (options, a device missing), inconsistent (sizes).
  CalibrationRecorder(CalibrationCapturesWriter& writer, const RigDevices& devices,
                      structured_light::PatternSequence sequence, const PhotoAndScanOptions& options = {},
                      CaptureHooks* hooks = nullptr);

  // Records pose `index` into poses/NNN (calibration_pose_name) and commits it. Files are written
  // before the commit, each atomically, so an interruption leaves the pose uncommitted and the
  // captures as they were. Throws facecap::Error: usage (an index outside 0..999), inconsistent
  // (already committed), the devices' errors, io.
  CaptureSummary record(int index);

 private:
  CalibrationCapturesWriter& writer_;
  PhotoAndScan capture_;
  CaptureHooks* hooks_;
  CaptureHooks no_hooks_;
};

}  // namespace facecap::capture
