#include "facecap/capture/calibration_recorder.h"

namespace facecap::capture {

CalibrationRecorder::CalibrationRecorder(CalibrationCapturesWriter& writer, const RigDevices& devices,
                                         structured_light::PatternSequence sequence, const PhotoAndScanOptions& options,
                                         CaptureHooks* hooks)
    : writer_(writer), capture_(devices, std::move(sequence), options, "calibration recorder"),
      hooks_(hooks ? hooks : &no_hooks_) {}

CaptureSummary CalibrationRecorder::record(int index) {
  const std::string name = calibration_pose_name(index);
  writer_.require_uncommitted(name);
  // A pose is committed once: it has no retakes, so every recording of it is attempt 1.
  return capture_.record(writer_.pose_dir(name), "range", name, index, 1, *hooks_, [&] {
    writer_.commit_pose(name);
    return writer_.pose_dir(name);
  });
}

}  // namespace facecap::capture
