#pragma once
// How far out a lens model can be trusted: the radius up to which its radial distortion keeps
// growing with the distance from the axis. Beyond it the model folds back, and a point far outside
// the view could land on the image. Internal to fusion's texture bake and its debug pictures.

#include "facecap/core/camera_model.h"

namespace facecap::fusion::internal {

// The squared normalised radius (x/z, y/z) up to which the radial distortion grows monotonically.
// Searched up to radius 3 (72 degrees off the axis), far beyond a face camera's view.
double monotonic_radius_squared(const CameraModel& camera);

// In front of the camera and inside the radius where the lens model is one-to-one.
inline bool within_lens(double x, double y, double z, double max_radius_squared) {
  return z > 0 && x * x + y * y <= max_radius_squared * z * z;
}

}  // namespace facecap::fusion::internal
