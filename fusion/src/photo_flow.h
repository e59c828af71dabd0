#pragma once
// Photo-consistency with the neutral for the fitting: where each vertex the neutral's photo shows
// has moved to in a take's photo, by dense optical flow between the two photos (OpenCV's DIS).

#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "facecap/core/camera_model.h"
#include "facecap/fusion/fitting.h"

namespace facecap::fusion {

struct FlowTarget {
  int vertex = 0;
  Eigen::Vector2d pixel;  // where the vertex should project in the take's photo
};

// For each vertex of `neutral` observed by its scan and facing the camera: its pixel p in the
// neutral's photo moved by the flow, p + flow(p), kept when the flow from the take back to the
// neutral returns within `consistency_px` of p (occlusions and the mouth's inside fail that).
std::vector<FlowTarget> flow_targets(const FitResult& neutral, const cv::Mat& neutral_photo, const cv::Mat& take_photo,
                                     const CameraModel& camera, double consistency_px);

}  // namespace facecap::fusion
