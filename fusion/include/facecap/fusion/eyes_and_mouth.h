#pragma once
// The parts a base-face model carries beside its face (blend/part.h) so that open lids and lips
// show eyeballs, teeth and a dark mouth instead of holes: "eye_left" and "eye_right" (eyeball.h),
// placed from the neutral fit's lid margins and textured from the neutral's photo, moving rigidly
// with the head in every target; and "mouth" (mouth_interior.h), whose lower half follows the jaw.
// Per target the head's and the jaw's motions come from the target's fit (take_motion.h). The
// parts' layouts and placements are in docs/formats.md, "Eyes and mouth interior".

#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "facecap/blend/part.h"
#include "facecap/core/camera_model.h"
#include "facecap/core/rigid3.h"
#include "facecap/fusion/eyeball.h"
#include "facecap/fusion/mouth_interior.h"
#include "facecap/fusion/wireframe.h"

namespace facecap::fusion {

struct EyesAndMouthOptions {
  EyeballOptions eyes;
  MouthInteriorOptions mouth;
  bool IsValid(std::string* error) const;
};

struct EyesAndMouthSummary {
  EyeballPlacement eye_left, eye_right;
  double eye_left_seen = 0, eye_right_seen = 0;  // fraction of each globe's front half sampled from the photo
  cv::Vec3f iris_left{0, 0, 0}, iris_right{0, 0, 0};  // BGR
  double widest_jaw_opening_deg = 0;  // the largest jaw rotation (relative to the head) over the targets
  std::string report() const;
};

// `neutral`: the neutral fit (wireframe topology) in frame m; `targets`: each target's fit, in the
// model's target order; `photo`: the neutral's photo (CV_8UC3) through `camera` at
// `camera_from_mesh` (the identity when the fits are in the photo camera's frame, as a model's
// meshes are). Returns the parts eye_left, eye_right and mouth with one placement per target.
// Deterministic. Throws facecap::Error: usage (invalid options), inconsistent (positions of another
// vertex count, a photo of another size than the camera's).
std::vector<blend::Part> make_eyes_and_mouth(const StandardWireframe& wireframe, const Eigen::Matrix3Xf& neutral,
                                             const std::vector<Eigen::Matrix3Xf>& targets, const cv::Mat& photo,
                                             const CameraModel& camera, const Rigid3d& camera_from_mesh,
                                             const EyesAndMouthOptions& options = {}, EyesAndMouthSummary* summary = nullptr);

}  // namespace facecap::fusion
