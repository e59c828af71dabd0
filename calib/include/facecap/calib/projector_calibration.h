#pragma once
// The projector as an inverse camera (Moreno & Taubin 2012): the range finder projects its
// Gray-code sequence on the board; the decoded map says which projector column/row lights each
// camera pixel; a homography fitted to the decoded map in a window around each board corner the
// camera found gives that corner's projector pixel with sub-pixel accuracy. The projector's
// intrinsics are then solved from those "projector views" exactly like a camera's.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "facecap/calib/board_detector.h"

namespace facecap::calib {

// A decoded sequence as `facecap decode` writes it (docs/formats.md) (and structured_light::decode
// returns it): per camera pixel the projector column and row (CV_32F, NaN where not decoded).
struct DecodedMap {
  cv::Mat column;
  cv::Mat row;
};

struct ProjectorCornerOptions {
  int half_window_px = 23;     // the window around a corner (Moreno & Taubin use 47 x 47 px)
  double min_decoded_fraction = 0.25;  // of the window's pixels, else the corner is dropped
  double max_fit_rms_px = 1.5;  // RMS of the decoded map about the local homography (projector px)

  bool IsValid(std::string* error) const;
};

// The projector pixel of every corner of `camera` (the camera's view of the board, taken under
// the white frame) for which the local homography of `decoded` is good. Ids are the camera's.
// image_width/height of the result are the projector's.
BoardObservation projector_corners(const BoardObservation& camera, const DecodedMap& decoded, int projector_width,
                                   int projector_height, const ProjectorCornerOptions& options = {});

}  // namespace facecap::calib
