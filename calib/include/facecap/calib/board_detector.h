#pragma once
// Finding a board's corners in an image, each identified by its board_corners() id, so that
// partial views and occlusion need no special case: what is found is listed, the rest is not.
//
//   charuco_apriltag  libapriltag finds the tag36h11 tags; each tag's homography predicts the
//                     checker corners of its square, refined to sub-pixel saddle points
//                     (cv::cornerSubPix, then a fit of a blurred X-junction to the pixels) and
//                     dropped if the refinement wanders (occlusion, blur).
//   charuco           cv::aruco markers, then cv::aruco::interpolateCornersCharuco.
//   chessboard        cv::findChessboardCornersSB (the whole board must be in view).
//   aprilgrid         the tag corners from libapriltag.

#include <Eigen/Core>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "facecap/calib/board.h"
#include "facecap/calib/tag_detector.h"

namespace facecap::calib {

// The corners of one board found in one image.
struct BoardObservation {
  int image_width = 0;
  int image_height = 0;
  std::vector<int> ids;                 // board_corners() ids, ascending
  std::vector<Eigen::Vector2d> pixels;  // facecap pixel convention, one per id
  int markers_found = 0;                // tags/markers decoded (0 for a chessboard)

  size_t size() const { return ids.size(); }
};

struct BoardDetectorOptions {
  TagDetectorOptions tags;
  // Largest distance (px) a saddle refinement may move a corner from its tag-predicted position.
  double max_refine_shift_px = 3.0;
  // Half-size (px) of the cornerSubPix window; 0 picks it from the local scale of the board so
  // that the window stays clear of the tags in the neighbouring white squares.
  int subpix_half_window_px = 0;
  // charuco_apriltag: after cornerSubPix, fit a blurred X-junction model to the window's pixels
  // (calib/src/internal/saddle_fit.h): cornerSubPix alone has a sub-pixel-phase error of
  // 0.03-0.05 px that does not average out over a pose set. Off: cornerSubPix only.
  bool saddle_fit = true;

  bool IsValid(std::string* error) const;
};

// Holds the detector state for one board. Not thread-safe: one detect() at a time.
class BoardDetector {
 public:
  // Throws facecap::Error (usage) for invalid options.
  explicit BoardDetector(const BoardSpec& spec, const BoardDetectorOptions& options = {});
  ~BoardDetector();
  BoardDetector(const BoardDetector&) = delete;
  BoardDetector& operator=(const BoardDetector&) = delete;

  // Every corner found (possibly none) in an image of any depth facecap reads, grey, BGR or BGRA.
  // Throws facecap::Error (malformed) for another channel count.
  BoardObservation detect(const cv::Mat& image) const;

  const BoardSpec& spec() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace facecap::calib
