#include "opencv_graycode_reference.h"

#include <cstdlib>

#include "facecap/core/error.h"

namespace facecap::test {

OpenCvGrayCodeReference::OpenCvGrayCodeReference(const structured_light::ScanFrames& scan, cv::Size projector) {
  if (scan.images.size() < 2) throw Error(ErrorKind::inconsistent, "OpenCV reference", "no white and black frames");
  cv::structured_light::GrayCodePattern::Params params;
  params.width = projector.width;
  params.height = projector.height;
  graycode_ = cv::structured_light::GrayCodePattern::create(params);
  graycode_->setBlackThreshold(kBlackThreshold);
  graycode_->setWhiteThreshold(kWhiteThreshold);
  patterns_.assign(scan.images.begin(), scan.images.end() - 2);
  white_ = scan.images[scan.images.size() - 2];
  black_ = scan.images[scan.images.size() - 1];
}

std::optional<cv::Point> OpenCvGrayCodeReference::projector_pixel(int x, int y) const {
  // OpenCV's shadow mask, as its decode() computes it from white and black.
  if (std::abs(int(white_.at<uchar>(y, x)) - int(black_.at<uchar>(y, x))) <= kBlackThreshold) return std::nullopt;
  cv::Point p;
  if (graycode_->getProjPixel(patterns_, x, y, p)) return std::nullopt;  // true = error
  return p;
}

}  // namespace facecap::test
