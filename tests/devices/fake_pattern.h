#pragma once
// The image Aravis's fake camera sends (arvfakecamera.c, "diagonal ramp"), so tests can check
// every pixel: at the default exposure (10 ms) and gain (0) its scale is exactly 1 and
// pixel(x, y) = (x + y + block_id) % 255, block_id being the 16-bit GigE Vision frame id that
// aravis:// unwraps into FrameMetadata::sequence.

#include <cstdint>
#include <opencv2/core.hpp>

namespace facecap::test {

inline std::uint64_t raw_block_id(std::uint64_t sequence) { return sequence <= 65535 ? sequence : (sequence - 1) % 65535 + 1; }

inline int count_pattern_mismatches(const cv::Mat& image, std::uint64_t sequence) {
  if (image.type() != CV_8UC1) return image.rows * image.cols;
  const std::uint64_t id = raw_block_id(sequence);
  int bad = 0;
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x)
      if (image.at<std::uint8_t>(y, x) != static_cast<std::uint8_t>((static_cast<std::uint64_t>(x + y) + id) % 255)) ++bad;
  return bad;
}

}  // namespace facecap::test
