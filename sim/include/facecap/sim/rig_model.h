#pragma once
// The virtual rig's geometry: a still camera (the rig frame), a range camera beside it and the
// range finder's projector 0.2-0.3 m from the range camera, all toed in to the subject.

#include <string>

#include "facecap/core/rig.h"

namespace facecap::sim {

struct SimRigOptions {
  int photo_width = 1280, photo_height = 1024;
  double photo_focal_px = 2400;       // at photo_width 1280; scaled with the width
  int range_width = 1280, range_height = 1024;
  double range_focal_px = 2200;       // at range_width 1280
  int projector_width = 1024, projector_height = 768;
  double projector_focal_px = 2000;
  double subject_distance_m = 0.7;    // along the photo camera's axis, to the face
  double range_camera_offset_m = 0.10;  // to the photo camera's right (+x)
  double projector_baseline_m = 0.25;   // from the range camera, to the left (-x)

  bool IsValid(std::string* error) const;
  // Photo and range cameras at WxH, focal lengths scaled with the width (the same lenses on a
  // smaller sensor readout, as a binning mode would give).
  void set_camera_size(int width, int height);
};

// The true rig: devices "photo", "range_camera", "range_projector" with realistic distortion.
Rig make_sim_rig(const SimRigOptions& options);

}  // namespace facecap::sim
