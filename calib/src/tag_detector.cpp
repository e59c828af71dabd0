// libapriltag behind facecap's conventions. libapriltag reports corners with the centre of the
// top-left pixel at (0.5, 0.5) and in the order bottom-left, bottom-right, top-right, top-left
// of the tag (counter-clockwise in its own y-up frame); both are converted here, once.
#include "facecap/calib/tag_detector.h"

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "facecap/core/error.h"

namespace facecap::calib {

bool TagDetectorOptions::IsValid(std::string* error) const {
  std::string why;
  if (!(quad_decimate >= 1 && quad_decimate <= 8)) why = "quad_decimate must be in [1, 8]";
  else if (!(quad_sigma >= 0 && quad_sigma <= 10)) why = "quad_sigma must be in [0, 10] px";
  else if (max_hamming < 0 || max_hamming > 2) why = "max_hamming must be 0, 1 or 2";
  else if (threads < 1 || threads > 64) why = "threads must be in [1, 64]";
  else if (!(decode_sharpening >= 0)) why = "decode_sharpening must not be negative";
  if (error) *error = why;
  return why.empty();
}

cv::Mat to_grey8(const cv::Mat& image) {
  // A caller's image of another channel count would reach the detectors as a grey one.
  if (image.channels() != 1 && image.channels() != 3 && image.channels() != 4)
    throw Error(ErrorKind::malformed, "board image",
                "has " + std::to_string(image.channels()) + " channels; grey, BGR or BGRA is needed");
  cv::Mat grey = image;
  if (grey.channels() == 3) cv::cvtColor(grey, grey, cv::COLOR_BGR2GRAY);
  else if (grey.channels() == 4) cv::cvtColor(grey, grey, cv::COLOR_BGRA2GRAY);
  if (grey.depth() == CV_16U) grey.convertTo(grey, CV_8U, 1.0 / 257.0);
  else if (grey.depth() != CV_8U) grey.convertTo(grey, CV_8U);
  return grey;
}

struct TagDetector::Impl {
  apriltag_family_t* family = nullptr;
  apriltag_detector_t* detector = nullptr;
  TagDetectorOptions options;
};

TagDetector::TagDetector(const TagDetectorOptions& options) : impl_(std::make_unique<Impl>()) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(ErrorKind::usage, "tag detector options", why);
  impl_->options = options;
  impl_->family = tag36h11_create();
  impl_->detector = apriltag_detector_create();
  apriltag_detector_add_family_bits(impl_->detector, impl_->family, options.max_hamming);
  impl_->detector->quad_decimate = static_cast<float>(options.quad_decimate);
  impl_->detector->quad_sigma = static_cast<float>(options.quad_sigma);
  impl_->detector->refine_edges = options.refine_edges;
  impl_->detector->decode_sharpening = options.decode_sharpening;
  impl_->detector->nthreads = options.threads;
}

TagDetector::~TagDetector() {
  apriltag_detector_destroy(impl_->detector);
  tag36h11_destroy(impl_->family);
}

std::vector<TagDetection> TagDetector::detect(const cv::Mat& image) const {
  cv::Mat grey = to_grey8(image);
  if (!grey.isContinuous()) grey = grey.clone();
  image_u8_t im{grey.cols, grey.rows, grey.cols, grey.data};
  zarray_t* found = apriltag_detector_detect(impl_->detector, &im);
  std::vector<TagDetection> out;
  for (int i = 0; i < zarray_size(found); ++i) {
    apriltag_detection_t* det = nullptr;
    zarray_get(found, i, &det);
    if (det->decision_margin < impl_->options.min_decision_margin) continue;
    TagDetection t;
    t.id = det->id;
    t.hamming = det->hamming;
    t.decision_margin = det->decision_margin;
    // libapriltag p[0..3] = bottom-left, bottom-right, top-right, top-left -> TL, TR, BR, BL.
    static constexpr int kFrom[4] = {3, 2, 1, 0};
    for (int k = 0; k < 4; ++k)
      t.corners[k] = Eigen::Vector2d(det->p[kFrom[k]][0] - 0.5, det->p[kFrom[k]][1] - 0.5);
    out.push_back(t);
  }
  apriltag_detections_destroy(found);
  std::sort(out.begin(), out.end(), [](const TagDetection& a, const TagDetection& b) { return a.id < b.id; });
  return out;
}

}  // namespace facecap::calib
