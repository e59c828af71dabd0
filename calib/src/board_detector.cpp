#include "facecap/calib/board_detector.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "facecap/core/error.h"
#include "internal/aruco_dictionary.h"
#include "internal/saddle_fit.h"

namespace facecap::calib {
namespace {

// A checker saddle seen on a ring around it alternates light and dark four times; an occluded,
// blurred-out or mispredicted corner does not. Samples the ring with bilinear interpolation.
bool looks_like_saddle(const cv::Mat& grey, const cv::Point2f& c, double radius) {
  constexpr int kSamples = 32;
  std::vector<double> ring(kSamples);
  for (int k = 0; k < kSamples; ++k) {
    const double a = 2 * M_PI * k / kSamples;
    const cv::Point2f p(c.x + static_cast<float>(radius * std::cos(a)), c.y + static_cast<float>(radius * std::sin(a)));
    if (p.x < 0 || p.y < 0 || p.x > grey.cols - 1.001f || p.y > grey.rows - 1.001f) return false;
    cv::Mat patch;
    cv::getRectSubPix(grey, cv::Size(1, 1), p, patch, CV_32F);
    ring[static_cast<size_t>(k)] = patch.at<float>(0, 0);
  }
  const auto [lo, hi] = std::minmax_element(ring.begin(), ring.end());
  if (*hi - *lo < 20) return false;  // no contrast
  const double mid = (*hi + *lo) / 2;
  int transitions = 0;
  for (int k = 0; k < kSamples; ++k)
    if ((ring[static_cast<size_t>(k)] > mid) != (ring[static_cast<size_t>((k + 1) % kSamples)] > mid)) ++transitions;
  return transitions == 4;
}

}  // namespace

bool BoardDetectorOptions::IsValid(std::string* error) const {
  std::string why;
  if (!tags.IsValid(&why)) why = "tags: " + why;
  else if (!(max_refine_shift_px > 0)) why = "max_refine_shift_px must be positive";
  else if (subpix_half_window_px < 0 || subpix_half_window_px > 50) why = "subpix_half_window_px must be in [0, 50]";
  if (error) *error = why;
  return why.empty();
}

struct BoardDetector::Impl {
  BoardSpec spec;
  BoardDetectorOptions options;
  std::unique_ptr<TagDetector> tags;
  cv::Ptr<cv::aruco::CharucoBoard> charuco;
  cv::Ptr<cv::aruco::Dictionary> dictionary;
  std::vector<BoardTag> board_tags;

  void detect_charuco_apriltag(const cv::Mat& grey, BoardObservation* obs) const;
  void detect_charuco(const cv::Mat& grey, BoardObservation* obs) const;
  void detect_chessboard(const cv::Mat& grey, BoardObservation* obs) const;
  void detect_aprilgrid(const cv::Mat& grey, BoardObservation* obs) const;
};

BoardDetector::BoardDetector(const BoardSpec& spec, const BoardDetectorOptions& options) : impl_(std::make_unique<Impl>()) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(ErrorKind::usage, "board detector options", why);
  if (why = spec.validate(); !why.empty()) throw Error(ErrorKind::malformed, "board", why);
  impl_->spec = spec;
  impl_->options = options;
  impl_->board_tags = board_tags(spec);
  if (spec.type == BoardType::charuco_apriltag || spec.type == BoardType::aprilgrid)
    impl_->tags = std::make_unique<TagDetector>(options.tags);
  if (spec.type == BoardType::charuco) {
    impl_->dictionary = detail::aruco_dictionary(spec.dictionary);
    impl_->charuco = cv::aruco::CharucoBoard::create(spec.squares_x, spec.squares_y, static_cast<float>(spec.square_size),
                                                     static_cast<float>(spec.marker_size), impl_->dictionary);
  }
}

BoardDetector::~BoardDetector() = default;

const BoardSpec& BoardDetector::spec() const { return impl_->spec; }

BoardObservation BoardDetector::detect(const cv::Mat& image) const {
  BoardObservation obs;
  obs.image_width = image.cols;
  obs.image_height = image.rows;
  if (image.empty()) return obs;
  const cv::Mat grey = to_grey8(image);
  switch (impl_->spec.type) {
    case BoardType::charuco_apriltag: impl_->detect_charuco_apriltag(grey, &obs); break;
    case BoardType::charuco: impl_->detect_charuco(grey, &obs); break;
    case BoardType::chessboard: impl_->detect_chessboard(grey, &obs); break;
    case BoardType::aprilgrid: impl_->detect_aprilgrid(grey, &obs); break;
  }
  return obs;
}

void BoardDetector::Impl::detect_charuco_apriltag(const cv::Mat& grey, BoardObservation* obs) const {
  const std::vector<TagDetection> found = tags->detect(grey);
  const int nx = spec.squares_x - 1;
  // Per inner corner: the sum of its predictions and the local scale (px per metre).
  struct Prediction {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    Eigen::Vector2d axis_x = Eigen::Vector2d::Zero(), axis_y = Eigen::Vector2d::Zero();  // image directions of the board's axes
    double scale = 0;
    int count = 0;
  };
  std::map<int, Prediction> predicted;
  int last_id = -1;
  for (const TagDetection& det : found) {
    if (det.id < 0 || det.id >= static_cast<int>(board_tags.size())) continue;  // a tag from another board
    if (det.id == last_id) continue;  // the same id twice (a reflection, a second board): trust neither copy
    last_id = det.id;
    ++obs->markers_found;
    const BoardTag& tag = board_tags[static_cast<size_t>(det.id)];
    std::vector<cv::Point2f> src, dst;
    for (int k = 0; k < 4; ++k) {
      src.emplace_back(static_cast<float>(tag.corners[k].x()), static_cast<float>(tag.corners[k].y()));
      dst.emplace_back(static_cast<float>(det.corners[k].x()), static_cast<float>(det.corners[k].y()));
    }
    const cv::Matx33d h = cv::getPerspectiveTransform(src, dst);
    const double side_px = ((det.corners[1] - det.corners[0]).norm() + (det.corners[2] - det.corners[1]).norm() +
                            (det.corners[3] - det.corners[2]).norm() + (det.corners[0] - det.corners[3]).norm()) / 4;
    const double scale = side_px / spec.marker_size;
    // The tag's white square: its top-left corner is one square up-left of the tag's centre.
    const int si = static_cast<int>(std::floor(tag.corners[0].x() / spec.square_size));
    const int sj = static_cast<int>(std::floor(tag.corners[0].y() / spec.square_size));
    for (int dj = 0; dj <= 1; ++dj) {
      for (int di = 0; di <= 1; ++di) {
        const int ci = si + di, cj = sj + dj;  // checker corner index on the full grid
        if (ci < 1 || cj < 1 || ci > nx || cj > spec.squares_y - 1) continue;
        const double bx = ci * spec.square_size, by = cj * spec.square_size, step = 0.25 * spec.square_size;
        const cv::Vec3d p = h * cv::Vec3d(bx, by, 1);
        const cv::Vec3d px = h * cv::Vec3d(bx + step, by, 1), py = h * cv::Vec3d(bx, by + step, 1);
        const Eigen::Vector2d at(p[0] / p[2], p[1] / p[2]);
        Prediction& pr = predicted[(cj - 1) * nx + (ci - 1)];
        pr.sum += at;
        pr.axis_x += (Eigen::Vector2d(px[0] / px[2], px[1] / px[2]) - at).normalized();
        pr.axis_y += (Eigen::Vector2d(py[0] / py[2], py[1] / py[2]) - at).normalized();
        pr.scale += scale;
        ++pr.count;
      }
    }
  }
  const cv::TermCriteria criteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 40, 0.005);
  for (const auto& [id, pr] : predicted) {
    const Eigen::Vector2d guess = pr.sum / pr.count;
    const double ppm = pr.scale / pr.count;
    // The window must stay inside the white margin between the corner and the neighbouring tags.
    const double clear_px = (spec.square_size - spec.marker_size) / 2 * ppm;
    const int half = options.subpix_half_window_px > 0
                         ? options.subpix_half_window_px
                         : std::clamp(static_cast<int>(std::floor(0.8 * clear_px)), 2, 15);
    if (guess.x() < half || guess.y() < half || guess.x() > grey.cols - 1 - half || guess.y() > grey.rows - 1 - half)
      continue;
    std::vector<cv::Point2f> corner{cv::Point2f(static_cast<float>(guess.x()), static_cast<float>(guess.y()))};
    cv::cornerSubPix(grey, corner, cv::Size(half, half), cv::Size(-1, -1), criteria);
    Eigen::Vector2d refined(corner[0].x, corner[0].y);
    if ((refined - guess).norm() > std::min(options.max_refine_shift_px, 0.75 * half)) continue;
    if (options.saddle_fit) {
      const detail::SaddleFit fit = detail::fit_saddle(grey, refined, std::atan2(pr.axis_x.y(), pr.axis_x.x()),
                                                       std::atan2(pr.axis_y.y(), pr.axis_y.x()), half);
      // A fit that fails (window at the image edge, a tag's edge in it) keeps cornerSubPix's
      // answer, which the saddle test below still judges.
      if (fit.ok && (fit.corner - refined).norm() < 0.5) refined = fit.corner;
      corner[0] = cv::Point2f(static_cast<float>(refined.x()), static_cast<float>(refined.y()));
    }
    if (!looks_like_saddle(grey, corner[0], std::max(1.5, 0.7 * half))) continue;
    obs->ids.push_back(id);
    obs->pixels.push_back(refined);
  }
}

void BoardDetector::Impl::detect_charuco(const cv::Mat& grey, BoardObservation* obs) const {
  std::vector<int> marker_ids;
  std::vector<std::vector<cv::Point2f>> marker_corners, rejected;
  cv::Ptr<cv::aruco::DetectorParameters> params = cv::aruco::DetectorParameters::create();
  cv::aruco::detectMarkers(grey, dictionary, marker_corners, marker_ids, params, rejected);
  // Markers not on this board (ids beyond it) must not vote for its corners.
  std::vector<int> ids_on;
  std::vector<std::vector<cv::Point2f>> corners_on;
  for (size_t i = 0; i < marker_ids.size(); ++i) {
    if (marker_ids[i] >= 0 && marker_ids[i] < static_cast<int>(board_tags.size())) {
      ids_on.push_back(marker_ids[i]);
      corners_on.push_back(marker_corners[i]);
    }
  }
  obs->markers_found = static_cast<int>(ids_on.size());
  if (ids_on.empty()) return;
  std::vector<cv::Point2f> corners;
  std::vector<int> ids;
  cv::aruco::interpolateCornersCharuco(corners_on, ids_on, grey, charuco, corners, ids);
  std::vector<std::pair<int, Eigen::Vector2d>> sorted;
  for (size_t i = 0; i < ids.size(); ++i) sorted.emplace_back(ids[i], Eigen::Vector2d(corners[i].x, corners[i].y));
  std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [id, p] : sorted) {
    obs->ids.push_back(id);
    obs->pixels.push_back(p);
  }
}

void BoardDetector::Impl::detect_chessboard(const cv::Mat& grey, BoardObservation* obs) const {
  const cv::Size pattern(spec.squares_x - 1, spec.squares_y - 1);
  std::vector<cv::Point2f> corners;
  // OpenCV's classic finder on a half-size copy (fast), refined to sub-pixel saddles at full
  // size; the sector-based finder (robust but about a second per megapixel) only when it fails.
  cv::Mat half;
  cv::resize(grey, half, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
  if (cv::findChessboardCorners(half, pattern, corners, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) {
    for (auto& c : corners) c = c * 2.0f + cv::Point2f(0.5f, 0.5f);  // half-size pixel centres -> full size
    // Window: a third of the smallest spacing between neighbouring corners, so it holds one saddle.
    double spacing = 1e9;
    for (int j = 0; j < pattern.height; ++j)
      for (int i = 0; i + 1 < pattern.width; ++i)
        spacing = std::min(spacing, static_cast<double>(cv::norm(corners[static_cast<size_t>(j * pattern.width + i + 1)] -
                                                                 corners[static_cast<size_t>(j * pattern.width + i)])));
    const int win = std::clamp(static_cast<int>(spacing / 3), 3, 15);
    cv::cornerSubPix(grey, corners, cv::Size(win, win), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 40, 0.005));
  } else if (!cv::findChessboardCornersSB(grey, pattern, corners, cv::CALIB_CB_EXHAUSTIVE | cv::CALIB_CB_ACCURACY)) {
    return;
  }
  // A chessboard has no marker to tell its ends apart: OpenCV may list it from either end. We
  // take the end nearer the image's top-left as corner 0, so a pose sequence stays consistent.
  if (corners.front().x + corners.front().y > corners.back().x + corners.back().y)
    std::reverse(corners.begin(), corners.end());
  for (size_t i = 0; i < corners.size(); ++i) {
    obs->ids.push_back(static_cast<int>(i));
    obs->pixels.emplace_back(corners[i].x, corners[i].y);
  }
}

void BoardDetector::Impl::detect_aprilgrid(const cv::Mat& grey, BoardObservation* obs) const {
  int last_id = -1;
  for (const TagDetection& det : tags->detect(grey)) {
    if (det.id < 0 || det.id >= static_cast<int>(board_tags.size()) || det.id == last_id) continue;
    last_id = det.id;
    ++obs->markers_found;
    for (int k = 0; k < 4; ++k) {
      obs->ids.push_back(4 * det.id + k);
      obs->pixels.push_back(det.corners[k]);
    }
  }
}

}  // namespace facecap::calib
