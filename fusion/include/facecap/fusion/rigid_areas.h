#pragma once
// The rigid areas of a face in its photo, from the 68 iBUG landmarks: the forehead above the brows
// and the nose bridge between the eyes. Expressions move the brows, lids, cheeks, mouth and jaw;
// the skull shows through the skin only there, so registration between takes is restricted to them.
//
//   forehead:    the brow line (points 17-26) raised along the face's up direction (nose tip 30 to
//                nose root 27) by forehead_gap, up to forehead_height; both in nose lengths
//                (|27 - 30|), so the areas scale with the face in the photo and turn with its roll.
//   nose bridge: the band around the nose's ridge from the root 27 to point 29, half as wide as
//                bridge_half_width inner-canthus distances (|39 - 42|).
//
// Landmarks are photo pixels, the centre of the top-left pixel at (0, 0) (docs/architecture.md).

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace facecap::fusion {

struct RigidAreaOptions {
  // Above the brows by half a nose length: brow_raise lifts the brows and the skin just above them
  // (on the virtual subject at 320x256, 0.25 left 1.6 mm of neutral_from_take error there, 0.5 1.3 mm).
  double forehead_gap = 0.5;
  double forehead_height = 1.1;   // nose lengths above the brow line: most of the forehead
  double bridge_half_width = 0.3; // inner-canthus distances either side of the ridge
  bool forehead = true, nose_bridge = true;
  bool IsValid(std::string* error) const;
};

// CV_8U of `photo_size`, 255 inside the rigid areas. Throws facecap::Error: usage (options),
// malformed (not 68 finite points, or a degenerate face: nose or eyes of no length).
cv::Mat rigid_area_mask(const std::vector<Eigen::Vector2d>& landmarks, cv::Size photo_size,
                        const RigidAreaOptions& options = {});
// The same for points as OpenCV holds them (the landmark detector's).
cv::Mat rigid_area_mask(const std::vector<cv::Point2d>& landmarks, cv::Size photo_size,
                        const RigidAreaOptions& options = {});

}  // namespace facecap::fusion
