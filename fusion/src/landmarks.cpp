#include "facecap/fusion/landmarks.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "facecap/core/error.h"
#include "facecap/fusion/ibug68.h"

namespace facecap::fusion {

namespace {

// The network cannot place points in less than a few of its input pixels; a smaller square (points
// collapsed onto one spot) would only divide by nothing.
constexpr double kMinCropSide = 16;

// The square of side `scale` * box side, centred on the box moved down by `shift` of its side.
cv::Rect2d square_around(const cv::Rect2d& box, double scale, double shift) {
  const double side = std::max(std::max(box.width, box.height) * scale, kMinCropSide);
  const cv::Point2d centre(box.x + box.width / 2, box.y + box.height / 2 + shift * box.height);
  return {centre.x - side / 2, centre.y - side / 2, side, side};
}

// The network's input: `square` (edges in pixel coordinates) resampled to 112x112, with a blur
// that keeps the downsampling from aliasing; outside the photo is black, as face-api pads.
cv::Mat crop_input(const cv::Mat& bgr, const cv::Rect2d& square) {
  const double step = square.width / LandmarkNet::kInputSize;  // photo pixels per input pixel
  const int margin = int(std::ceil(2 * step)) + 2;
  const cv::Rect roi = cv::Rect(int(std::floor(square.x)) - margin, int(std::floor(square.y)) - margin,
                                int(std::ceil(square.width)) + 2 * margin, int(std::ceil(square.height)) + 2 * margin) &
                       cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (roi.empty()) return cv::Mat(LandmarkNet::kInputSize, LandmarkNet::kInputSize, CV_8UC3, cv::Scalar::all(0));
  cv::Mat region = bgr(roi).clone();
  if (step > 1) cv::GaussianBlur(region, region, cv::Size(), 0.45 * step);
  // Input pixel j's centre lies at square.x + (j + 0.5) * step in the photo.
  const cv::Matx23d input_from_photo(1 / step, 0, -(square.x - roi.x) / step - 0.5, 0, 1 / step,
                                     -(square.y - roi.y) / step - 0.5);
  cv::Mat input;
  cv::warpAffine(region, input, input_from_photo, cv::Size(LandmarkNet::kInputSize, LandmarkNet::kInputSize),
                 cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
  return input;
}

}  // namespace

std::string_view to_string(LandmarkSource source) {
  return source == LandmarkSource::detector ? "detector" : "operator";
}

bool LandmarkDetectorOptions::IsValid(std::string* error) const {
  if (!face_box.IsValid(error) || !refine.IsValid(error)) return false;
  if (!(box_crop_scale > 0.5 && box_crop_scale < 4 && points_crop_scale > 0.5 && points_crop_scale < 4 &&
        std::abs(box_shift) < 1)) {
    if (error) *error = "crop scales must be in (0.5, 4) and the box shift in (-1, 1)";
    return false;
  }
  return true;
}

cv::Rect2d crop_around_points(const std::vector<cv::Point2d>& points, double scale) {
  cv::Point2d lo = points.front(), hi = points.front();
  for (const cv::Point2d& p : points) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  }
  return square_around(cv::Rect2d(lo, hi), scale, 0.0);
}

std::optional<FaceLandmarks> all_from_operator(const LandmarkOverrides& overrides) {
  FaceLandmarks out;
  for (const auto& p : overrides) {
    if (!p) return std::nullopt;
    out.points.push_back(*p);
  }
  out.sources.assign(out.points.size(), LandmarkSource::operator_file);
  return out;
}

LandmarkDetector::LandmarkDetector(LandmarkNet net, FaceFinder faces, LandmarkDetectorOptions options)
    : net_(std::move(net)), faces_(std::move(faces)), options_(options) {
  std::string why;
  if (!options_.IsValid(&why)) throw Error(ErrorKind::usage, "landmark detector options", why);
}

LandmarkDetector LandmarkDetector::load_default(LandmarkDetectorOptions options) {
  return LandmarkDetector(LandmarkNet::load_default(), FaceFinder(kDebianFaceCascade, options.face_box), options);
}

std::vector<cv::Point2d> LandmarkDetector::network_points(const cv::Mat& bgr, const cv::Rect2d& square) const {
  const double step = square.width / LandmarkNet::kInputSize;
  const cv::Mat input = crop_input(bgr, square);
  std::vector<cv::Point2f> crop_points = net_.run(input);
  if (options_.mirror_average) {
    cv::Mat mirrored;
    cv::flip(input, mirrored, 1);
    const std::vector<cv::Point2f> seen = net_.run(mirrored);
    constexpr auto mirror = ibug_mirror();
    constexpr float last = LandmarkNet::kInputSize - 1;  // x -> last - x mirrors pixel centres
    for (int i = 0; i < kIbugPoints; ++i) {
      const cv::Point2f& m = seen[mirror[i]];
      crop_points[i] = 0.5f * (crop_points[i] + cv::Point2f(last - m.x, m.y));
    }
  }
  std::vector<cv::Point2d> points;
  for (const cv::Point2f& p : crop_points) points.emplace_back(square.x + (p.x + 0.5) * step, square.y + (p.y + 0.5) * step);
  return points;
}

FaceLandmarks LandmarkDetector::detect(const cv::Mat& photo, const std::string& subject) {
  return detect(photo, subject, LandmarkOverrides(kIbugPoints));
}

FaceLandmarks LandmarkDetector::detect(const cv::Mat& photo, const std::string& subject,
                                       const LandmarkOverrides& overrides) {
  if (overrides.size() != std::size_t(kIbugPoints))
    throw Error(ErrorKind::inconsistent, subject, "the landmark overrides do not hold 68 points");
  if (auto given = all_from_operator(overrides)) return *given;
  if (photo.empty()) throw Error(ErrorKind::malformed, subject, "the photo is empty");
  if (photo.depth() != CV_8U && photo.depth() != CV_16U)
    throw Error(ErrorKind::malformed, subject, "the photo is neither 8- nor 16-bit");
  FaceLandmarks out;
  const cv::Mat bgr = bgr8(photo);
  out.face_box = faces_.find(bgr);
  if (!out.face_box)
    throw Error(ErrorKind::malformed, subject,
                "no face found; give its landmarks in a file (facecap landmarks --landmarks FILE, or --landmarks DIR "
                "holding NAME.pts or NAME.json)");
  out.points = network_points(bgr, square_around(*out.face_box, options_.box_crop_scale, options_.box_shift));
  out.points = network_points(bgr, crop_around_points(out.points, options_.points_crop_scale));
  refine_landmarks(grey8(photo), out.points, options_.refine);
  out.sources.assign(kIbugPoints, LandmarkSource::detector);
  for (int i = 0; i < kIbugPoints; ++i)
    if (overrides[i]) {
      out.points[i] = *overrides[i];
      out.sources[i] = LandmarkSource::operator_file;
    }
  return out;
}

}  // namespace facecap::fusion
