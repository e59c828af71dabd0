#include "facecap/fusion/face_box.h"

#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>
#include <vector>

#include "facecap/core/error.h"

namespace facecap::fusion {
namespace fs = std::filesystem;

namespace {

cv::Mat depth8(const cv::Mat& photo) {
  if (photo.depth() == CV_8U) return photo;
  if (photo.depth() != CV_16U) throw Error(ErrorKind::malformed, "photo", "is neither 8- nor 16-bit");
  cv::Mat out;
  photo.convertTo(out, CV_8U, 1.0 / 257.0);
  return out;
}

// An 8-bit image of 1 to 4 channels (2: grey with alpha, as PNG stores it) as grey (1) or BGR (3).
cv::Mat with_channels(const cv::Mat& image, int channels) {
  if (image.channels() == channels) return image;
  if (image.channels() == 2) {
    cv::Mat grey;
    cv::extractChannel(image, grey, 0);
    return with_channels(grey, channels);
  }
  static constexpr int kCodes[2][5] = {{0, 0, 0, cv::COLOR_BGR2GRAY, cv::COLOR_BGRA2GRAY},
                                       {0, cv::COLOR_GRAY2BGR, 0, 0, cv::COLOR_BGRA2BGR}};
  cv::Mat out;
  cv::cvtColor(image, out, kCodes[channels == 3][image.channels()]);
  return out;
}

// Larger faces found by more of the cascade's overlapping windows win (a false face, a hand or a
// fold of cloth, is found by few); of faces that score alike, the one nearer the centre.
double face_score(const cv::Rect& r, int windows, const cv::Size& image) {
  const cv::Point2d centre(image.width / 2.0, image.height / 2.0);
  const cv::Point2d c(r.x + r.width / 2.0, r.y + r.height / 2.0);
  const double off_centre = cv::norm(c - centre) / cv::norm(centre);
  return double(r.area()) * windows * (1.0 - 0.1 * off_centre);
}

}  // namespace

cv::Mat grey8(const cv::Mat& photo) { return with_channels(depth8(photo), 1); }
cv::Mat bgr8(const cv::Mat& photo) { return with_channels(depth8(photo), 3); }

bool FaceBoxOptions::IsValid(std::string* error) const {
  if (!(min_face_fraction > 0 && min_face_fraction <= 1)) {
    if (error) *error = "min_face_fraction must be in (0, 1]";
    return false;
  }
  if (detection_side_px < 64) {
    if (error) *error = "detection_side_px must be at least 64";
    return false;
  }
  return true;
}

struct FaceFinder::Impl {
  cv::CascadeClassifier cascade;
  FaceBoxOptions options;
};

FaceFinder::FaceFinder(const fs::path& cascade, FaceBoxOptions options) : impl_(std::make_unique<Impl>()) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(ErrorKind::usage, "face box options", why);
  std::error_code ec;
  if (!fs::is_regular_file(cascade, ec))
    throw Error(ErrorKind::file_not_found, cascade.string(),
                "no face cascade (Debian's opencv-data installs it; run scripts/setup.sh)");
  if (!impl_->cascade.load(cascade.string()))
    throw Error(ErrorKind::malformed, cascade.string(), "not an OpenCV cascade classifier");
  impl_->options = options;
}

FaceFinder::~FaceFinder() = default;
FaceFinder::FaceFinder(FaceFinder&&) noexcept = default;
FaceFinder& FaceFinder::operator=(FaceFinder&&) noexcept = default;

std::optional<cv::Rect2d> FaceFinder::find(const cv::Mat& photo) {
  const cv::Mat grey = grey8(photo);
  const int shorter = std::min(grey.rows, grey.cols);
  const double scale = std::min(1.0, double(impl_->options.detection_side_px) / shorter);
  cv::Mat small;
  cv::resize(grey, small, cv::Size(), scale, scale, cv::INTER_AREA);
  const int min_side = std::max(20, int(impl_->options.min_face_fraction * shorter * scale));
  std::vector<cv::Rect> faces;
  std::vector<int> windows;
  impl_->cascade.detectMultiScale(small, faces, windows, 1.05, 3, 0, cv::Size(min_side, min_side));
  if (faces.empty()) return std::nullopt;
  std::size_t best = 0;
  for (std::size_t i = 1; i < faces.size(); ++i)
    if (face_score(faces[i], windows[i], small.size()) > face_score(faces[best], windows[best], small.size())) best = i;
  const cv::Rect& face = faces[best];
  // Back to photo pixels: the box's left edge, x - 0.5 in the small image's pixel-centre
  // coordinates, is x / scale - 0.5 in the photo's.
  return cv::Rect2d(face.x / scale - 0.5, face.y / scale - 0.5, face.width / scale, face.height / scale);
}

}  // namespace facecap::fusion
