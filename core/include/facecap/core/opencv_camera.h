#pragma once
// The camera model and rigid transforms in the forms OpenCV's calib3d functions take: a 3x3 camera
// matrix, distortion coefficients (k1 k2 p1 p2 k3: OpenCV's order and model, so a CameraModel
// projects exactly as cv::projectPoints does) and a pose as Rodrigues vector + translation.

#include <opencv2/core.hpp>

#include "facecap/core/camera_model.h"
#include "facecap/core/rigid3.h"

namespace facecap {

cv::Mat opencv_camera_matrix(const CameraModel& model);  // CV_64F 3x3
cv::Mat opencv_distortion(const CameraModel& model);     // CV_64F 1x5

// camera_from_object as OpenCV's rvec (axis times angle) and tvec, both CV_64F 3x1, and back.
void to_opencv_pose(const Rigid3d& camera_from_object, cv::Mat& rvec, cv::Mat& tvec);
Rigid3d from_opencv_pose(const cv::Mat& rvec, const cv::Mat& tvec);

}  // namespace facecap
