#include "facecap/devices/pixel_encode.h"

#include <opencv2/imgproc.hpp>
#include <string>

#include "facecap/core/error.h"

namespace facecap::devices {
namespace {

cv::Mat as_8bit(const cv::Mat& image) {
  if (image.depth() == CV_8U) return image;
  cv::Mat out;
  image.convertTo(out, CV_8U, 1.0 / 257.0);
  return out;
}

cv::Mat as_grey(const cv::Mat& image) {
  if (image.channels() == 1) return image;
  cv::Mat out;
  cv::cvtColor(image, out, cv::COLOR_BGR2GRAY);
  return out;
}

cv::Mat as_bgr(const cv::Mat& image) {
  const cv::Mat eight = as_8bit(image);
  if (eight.channels() == 3) return eight;
  cv::Mat out;
  cv::cvtColor(eight, out, cv::COLOR_GRAY2BGR);
  return out;
}

// The BGR channel each filter of the 2x2 block at (0,0) passes, row by row: "RGGB" for bayer_rg8.
const char* bayer_layout(PixelFormat format) {
  switch (format) {
    case PixelFormat::bayer_rg8: return "RGGB";
    case PixelFormat::bayer_gr8: return "GRBG";
    case PixelFormat::bayer_gb8: return "GBRG";
    case PixelFormat::bayer_bg8: return "BGGR";
    default: return nullptr;
  }
}

cv::Mat mosaic(const cv::Mat& bgr, const char* layout) {
  int channel[4];
  for (int k = 0; k < 4; ++k) channel[k] = layout[k] == 'B' ? 0 : layout[k] == 'G' ? 1 : 2;
  cv::Mat out(bgr.size(), CV_8UC1);
  for (int y = 0; y < bgr.rows; ++y) {
    const auto* in = bgr.ptr<cv::Vec3b>(y);
    auto* row = out.ptr<std::uint8_t>(y);
    const int* phase = channel + 2 * (y % 2);
    for (int x = 0; x < bgr.cols; ++x) row[x] = in[x][phase[x % 2]];
  }
  return out;
}

}  // namespace

bool can_encode(PixelFormat format) noexcept { return format != PixelFormat::yuyv && format != PixelFormat::mjpeg; }

cv::Mat encode_image(const cv::Mat& image, PixelFormat format) {
  const int type = image.type();
  if (image.empty() || (type != CV_8UC1 && type != CV_16UC1 && type != CV_8UC3))
    throw Error(ErrorKind::unsupported_setting, "pixel encoder", "takes 8-bit grey or BGR, or 16-bit grey images");
  cv::Mat out;
  switch (format) {
    case PixelFormat::mono8: return as_8bit(as_grey(image)).clone();
    case PixelFormat::mono16:
      if (image.depth() == CV_16U) return image.clone();
      as_grey(image).convertTo(out, CV_16U, 257.0);
      return out;
    case PixelFormat::bgr8: return as_bgr(image).clone();
    case PixelFormat::rgb8: cv::cvtColor(as_bgr(image), out, cv::COLOR_BGR2RGB); return out;
    case PixelFormat::bayer_rg8:
    case PixelFormat::bayer_gr8:
    case PixelFormat::bayer_gb8:
    case PixelFormat::bayer_bg8: return mosaic(as_bgr(image), bayer_layout(format));
    case PixelFormat::yuyv:
    case PixelFormat::mjpeg: break;
  }
  throw Error(ErrorKind::unsupported_setting, "pixel encoder",
              "cannot encode pixel format " + std::string(to_string(format)));
}

}  // namespace facecap::devices
