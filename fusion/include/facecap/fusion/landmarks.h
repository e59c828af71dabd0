#pragma once
// The 68 iBUG landmarks of a photo (docs/accuracy.md, "Landmarks"): the face's box from the cascade
// (face_box.h), a square crop around it through the landmark network (landmark_net.h), a second
// crop framed by the first pass's points (the network was trained on crops framed like that, not
// like the cascade's boxes), each pass averaged with the network's view of the mirror image, then
// optionally refined at full resolution (landmark_refine.h; off by default, see there). An
// operator's landmark file (landmark_files.h) overrides the detector point by point.
//
// Pixels: the project's convention, the top-left pixel's centre at (0, 0). Threads: one detector is
// used from one thread at a time.

#include <optional>
#include <opencv2/core.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "facecap/fusion/face_box.h"
#include "facecap/fusion/landmark_files.h"
#include "facecap/fusion/landmark_net.h"
#include "facecap/fusion/landmark_refine.h"

namespace facecap::fusion {

enum class LandmarkSource { detector, operator_file };
std::string_view to_string(LandmarkSource source);

struct FaceLandmarks {
  std::vector<cv::Point2d> points;       // 68, iBUG order
  std::vector<LandmarkSource> sources;   // per point
  // The cascade's face box (edges in pixel coordinates); empty when the operator's file gave every
  // point and the detector did not run.
  std::optional<cv::Rect2d> face_box;
};

struct LandmarkDetectorOptions {
  FaceBoxOptions face_box;
  RefineOptions refine;
  // The network's crop: a square of this many times the cascade box's side, centred on the box
  // shifted down by `box_shift` of its side (the cascade frames brows to mouth, the network wants
  // the whole face) ...
  double box_crop_scale = 1.25, box_shift = 0.08;
  // ... then a square of this many times the first pass's points' larger extent, centred on them.
  double points_crop_scale = 1.1;
  // Each pass averages the network's points on the crop and on its mirror image (the points of
  // the mirror image mirrored back): the network is not exactly symmetric, and the average of the
  // two views cuts its error on the rig by about a seventh (docs/accuracy.md, "Landmarks").
  bool mirror_average = true;
  bool IsValid(std::string* error) const;
};

class LandmarkDetector {
 public:
  // Takes the network and the face finder (moved in). Throws facecap::Error (usage) for options
  // that are not valid.
  LandmarkDetector(LandmarkNet net, FaceFinder faces, LandmarkDetectorOptions options = {});
  // The network setup cached and Debian's cascade (LandmarkNet::load_default, kDebianFaceCascade).
  static LandmarkDetector load_default(LandmarkDetectorOptions options = {});

  // The landmarks of `photo` (8- or 16-bit, grey, BGR or BGRA). `subject` names the photo or take
  // in errors. Throws facecap::Error (malformed) when no face is found, saying to give a
  // landmarks file.
  FaceLandmarks detect(const cv::Mat& photo, const std::string& subject);
  // As detect(), with the operator's points in place of the detector's; the detector runs only
  // when some point is left to it. Throws facecap::Error (inconsistent) when `overrides` does not
  // hold 68 entries.
  FaceLandmarks detect(const cv::Mat& photo, const std::string& subject, const LandmarkOverrides& overrides);

  // The network's points for a square crop (edges in pixel coordinates), in photo pixels: for
  // tests and for measuring the crop's framing.
  std::vector<cv::Point2d> network_points(const cv::Mat& bgr, const cv::Rect2d& square) const;
  const LandmarkDetectorOptions& options() const { return options_; }

 private:
  LandmarkNet net_;
  FaceFinder faces_;
  LandmarkDetectorOptions options_;
};

// The landmarks when `overrides` gives every point (then neither the network nor the cascade is
// needed), else nothing.
std::optional<FaceLandmarks> all_from_operator(const LandmarkOverrides& overrides);

// The square crop around `points` that the second pass uses (points_crop_scale).
cv::Rect2d crop_around_points(const std::vector<cv::Point2d>& points, double scale);

}  // namespace facecap::fusion
