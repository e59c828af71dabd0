#pragma once
// OpenCV's own Gray-code decoding (cv::structured_light::GrayCodePattern), the peer that the
// decoder's test checks agreement with and its benchmark times: one place that sets it up, so the
// two compare against the same reference.

#include <opencv2/core.hpp>
#include <opencv2/structured_light.hpp>
#include <optional>
#include <vector>

#include "facecap/structured_light/scan_frames.h"

namespace facecap::test {

class OpenCvGrayCodeReference {
 public:
  // The reference thresholds of OpenCV's own decoding sample: a pixel is lit when white and black
  // differ by more than kBlackThreshold, a bit is trusted when its pattern and inverse differ by
  // more than kWhiteThreshold.
  static constexpr int kBlackThreshold = 40;
  static constexpr int kWhiteThreshold = 5;

  // A capture in OpenCV's layout (structured_light::opencv_graycode_layout: the pattern pairs,
  // then white, then black) of a projector of `projector` size. The frames are shared, not copied.
  OpenCvGrayCodeReference(const structured_light::ScanFrames& scan, cv::Size projector);

  // The projector pixel OpenCV decodes at camera pixel (x, y), or nothing where its shadow mask
  // leaves the pixel out or getProjPixel reports an error.
  std::optional<cv::Point> projector_pixel(int x, int y) const;

  cv::Size camera_size() const { return white_.size(); }

 private:
  cv::Ptr<cv::structured_light::GrayCodePattern> graycode_;
  std::vector<cv::Mat> patterns_;
  cv::Mat white_, black_;
};

}  // namespace facecap::test
