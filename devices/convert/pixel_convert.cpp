#include "facecap/devices/pixel_convert.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "facecap/core/error.h"

namespace facecap::devices {

std::size_t packed_row_bytes(PixelFormat format, int width) noexcept {
  const auto w = static_cast<std::size_t>(width > 0 ? width : 0);
  switch (format) {
    case PixelFormat::mono8:
    case PixelFormat::bayer_rg8:
    case PixelFormat::bayer_gr8:
    case PixelFormat::bayer_gb8:
    case PixelFormat::bayer_bg8: return w;
    case PixelFormat::mono16:
    case PixelFormat::yuyv: return 2 * w;
    case PixelFormat::bgr8:
    case PixelFormat::rgb8: return 3 * w;
    case PixelFormat::mjpeg: return 0;
  }
  return 0;
}

cv::Mat convert_buffer(PixelFormat format, const std::uint8_t* data, std::size_t size, int width, int height,
                       std::size_t stride, const std::string& device) {
  if (data == nullptr || width <= 0 || height <= 0) {
    throw Error(ErrorKind::incomplete_frame, device, "empty frame buffer");
  }
  if (format == PixelFormat::mjpeg) {
    // A UVC camera sends one JPEG per frame; a truncated one fails to decode or decodes short.
    const cv::Mat encoded(1, static_cast<int>(size), CV_8UC1, const_cast<std::uint8_t*>(data));
    cv::Mat image = cv::imdecode(encoded, cv::IMREAD_COLOR);
    if (image.empty()) throw Error(ErrorKind::incomplete_frame, device, "MJPEG frame does not decode");
    if (image.cols != width || image.rows != height) {
      throw Error(ErrorKind::incomplete_frame, device,
                  "MJPEG frame is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) + ", expected " +
                      std::to_string(width) + "x" + std::to_string(height));
    }
    return image;
  }
  const std::size_t row = packed_row_bytes(format, width);
  if (stride == 0) stride = row;
  if (stride < row) throw Error(ErrorKind::incomplete_frame, device, "row stride shorter than a row");
  const std::size_t needed = stride * static_cast<std::size_t>(height - 1) + row;
  if (size < needed) {
    throw Error(ErrorKind::incomplete_frame, device,
                "frame buffer holds " + std::to_string(size) + " bytes, the image needs " + std::to_string(needed));
  }
  auto* p = const_cast<std::uint8_t*>(data);
  auto view = [&](int type) { return cv::Mat(height, width, type, p, stride); };
  cv::Mat out;
  switch (format) {
    case PixelFormat::mono8: return view(CV_8UC1).clone();
    case PixelFormat::mono16: return view(CV_16UC1).clone();  // GenICam and V4L2 Y16 are little-endian
    case PixelFormat::bgr8: return view(CV_8UC3).clone();
    case PixelFormat::rgb8: cv::cvtColor(view(CV_8UC3), out, cv::COLOR_RGB2BGR); return out;
    case PixelFormat::yuyv: cv::cvtColor(view(CV_8UC2), out, cv::COLOR_YUV2BGR_YUYV); return out;
    // OpenCV names a Bayer layout by the 2x2 block starting at pixel (1,1), GenICam and V4L2 by
    // the block at (0,0); so a sensor's RGGB is OpenCV's BG, and so on (tested in pixel_convert_test).
    case PixelFormat::bayer_rg8: cv::cvtColor(view(CV_8UC1), out, cv::COLOR_BayerBG2BGR); return out;
    case PixelFormat::bayer_gr8: cv::cvtColor(view(CV_8UC1), out, cv::COLOR_BayerGB2BGR); return out;
    case PixelFormat::bayer_gb8: cv::cvtColor(view(CV_8UC1), out, cv::COLOR_BayerGR2BGR); return out;
    case PixelFormat::bayer_bg8: cv::cvtColor(view(CV_8UC1), out, cv::COLOR_BayerRG2BGR); return out;
    case PixelFormat::mjpeg: break;
  }
  throw Error(ErrorKind::internal, device, "unhandled pixel format");
}

}  // namespace facecap::devices
