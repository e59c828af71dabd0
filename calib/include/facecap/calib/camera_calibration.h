#pragma once
// Intrinsics of one camera (or of a projector seen as an inverse camera) from board views:
// pinhole + Brown-Conrady k1 k2 p1 p2 k3 (core's CameraModel), solved with Ceres.
//
// The solve runs in two stages: a robust (Huber) pass from OpenCV's initial guess, after which
// corners whose residual is far beyond the robust spread are rejected (and reported), then a plain
// least-squares pass on the inliers, whose covariance (ceres::Covariance, scaled by the residual
// variance) gives the parameters' standard deviations. Cross-validation solves each half of the
// views and reports how far the two models disagree in projection over the image (mrcal's test:
// the difference should be comparable to the uncertainty, not to the residual RMS).

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "facecap/calib/board.h"
#include "facecap/calib/board_detector.h"
#include "facecap/core/camera_model.h"
#include "facecap/core/error.h"
#include "facecap/core/rigid3.h"

namespace facecap::calib {

struct CameraCalibrationOptions {
  // Parameters held at their initial value (0 for distortion, OpenCV's guess for the rest), in
  // CameraModel's order fx fy cx cy k1 k2 p1 p2 k3.
  std::array<bool, CameraModel::kNumParams> fixed{};
  // Square pixels: fy is solved equal to fx (its `fixed` flag is then ignored).
  bool same_focal = false;
  double huber_px = 1.0;             // robust loss scale of the first pass
  double outlier_sigmas = 5.0;       // reject residuals beyond this many robust sigmas...
  double min_outlier_px = 1.0;       // ...but never below this many pixels
  int min_corners_per_view = 8;      // a view with fewer usable corners is left out
  int min_views = 3;
  int max_iterations = 200;
  bool cross_validate = true;        // solve each half of the views (needs 2 * min_views views)
  bool judge_views = true;           // leave-one-out: name views that add nothing or hurt
  int max_views_to_judge = 40;       // leave-one-out costs one solve per view

  bool IsValid(std::string* error) const;
  // Convenience: fix k3 (few views), or the tangential terms.
  void fix_k3() { fixed[CameraModel::kK3] = true; }
  void fix_tangential() { fixed[CameraModel::kP1] = fixed[CameraModel::kP2] = true; }
};

// One view given to the solver.
struct CalibrationView {
  std::string name;  // file name, for reports
  BoardObservation observation;
};

struct ViewReport {
  std::string name;
  int corners = 0;   // corners used
  int outliers = 0;  // corners rejected as outliers
  double rms_px = 0;
  Rigid3d camera_from_board;
  // "" when the view is fine; otherwise why it adds nothing or hurts (leave-one-out).
  std::string verdict;
};

struct OutlierCorner {
  std::string view;
  int corner_id = 0;
  double residual_px = 0;
};

struct CrossValidation {
  bool done = false;
  double rms_difference_px = 0;  // RMS over a grid covering the image
  double max_difference_px = 0;
  std::array<double, CameraModel::kNumParams> half_a{}, half_b{};
};

struct CameraCalibrationSummary {
  bool usable = false;  // the solve converged with enough views; otherwise `message` says why
  std::string message;
  // When not usable, what kind of failure it is (docs/errors.md): malformed when the views hold too
  // little to start a solve, check_failed when the solve ran and did not converge (the message then
  // carries Ceres' summary) or converged to a model that fails its own check.
  ErrorKind failure = ErrorKind::check_failed;
  CameraModel model;
  CameraModel::Params stddev{};  // one sigma per parameter (0 for fixed ones)
  // The intrinsics' 9x9 covariance (row-major, scaled like `stddev`), when the views determine it.
  std::optional<std::array<double, CameraModel::kNumParams * CameraModel::kNumParams>> covariance;
  double rms_px = 0;             // over all inlier corners
  int corners = 0;
  int iterations = 0;
  std::vector<ViewReport> views;  // the views used, in input order
  std::vector<std::string> views_left_out;  // too few corners
  std::vector<OutlierCorner> outliers;
  CrossValidation cross_validation;
  // Residual (observed - predicted) of every inlier corner: view index, pixel, residual.
  struct Residual {
    int view = 0;
    Eigen::Vector2d pixel, residual;
  };
  std::vector<Residual> residuals;

  std::string BriefReport() const;
  std::string FullReport() const;
  // Throws facecap::Error of kind `failure`, "SUBJECT: calibration failed: MESSAGE", when not usable.
  void require_usable(const std::string& subject) const;
};

// Calibrates from views of `board` taken at `width` x `height`. Views whose observation has another
// size are refused: facecap::Error (inconsistent) naming the view. Never throws for a solve that
// fails: the summary then says `usable = false`, why, and what kind of failure (require_usable()
// turns that into the error).
CameraCalibrationSummary calibrate_camera(const BoardSpec& board, const std::vector<CalibrationView>& views, int width,
                                          int height, const CameraCalibrationOptions& options = {});

}  // namespace facecap::calib
