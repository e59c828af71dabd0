#pragma once
// A base-face model built from the real LeePerrySmith head scan (the shipped asset
// face/leeperrysmith-head, "Infinite, 3D Head Scan" by Lee Perry-Smith, CC BY 3.0), standing in for
// the virtual rig's ground-truth model until the simulator writes one. Every base face gets a
// smooth, placed deformation of the real mesh, a faint colour change, and synthetic wrinkles
// painted along known polylines at known, different positions per target; the polylines are
// written into the model's wrinkles, so tests know exactly where every wrinkle is.

#include <string>
#include <vector>

#include "facecap/blend/model.h"

namespace facecap::test {

struct HeadModelOptions {
  int texture_size = 1024;    // the albedo is resized to this (it is 1024x1024)
  bool with_visemes = true;   // add viseme_aa and viseme_PP (geometry only)
};

// Wrinkle darkening profile: depth * exp(-d^2 / (2 sigma^2)), d the distance to the polyline.
inline constexpr float kWrinkleDepth = 70.0f;
inline constexpr float kWrinkleSigma = 1.2f;

blend::Model make_head_model(const HeadModelOptions& options = {});

// The scan as a mesh in the rig frame (metres, 0.6 m in front of the photo camera, facing it).
blend::Mesh load_head_mesh();
// The albedo as CV_8UC3 at `size` x `size`.
cv::Mat load_head_albedo(int size);

double distance_to_polyline(const cv::Point2f& p, const blend::Polyline& line);
void paint_wrinkle(cv::Mat& texture, const blend::Polyline& line, float depth, float sigma);

}  // namespace facecap::test
