// Pixel-format conversions of the V4L2 and Aravis backends, on buffers made from a real colour
// photograph (the head scan's albedo map): each buffer is what a camera delivering that format
// would send for that scene, built here by an independent route (per-pixel formulas, not the
// OpenCV calls the backend uses), so a wrong channel order or Bayer phase shows up as a large error.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "facecap/core/assets.h"
#include "facecap/core/error.h"
#include "facecap/core/image_io.h"
#include "facecap/devices/pixel_convert.h"
#include "facecap/devices/pixel_encode.h"
#include "test_support.h"

namespace facecap::devices {
namespace {

cv::Mat scene() {
  cv::Mat photo = read_image(asset_path("face/leeperrysmith-head/Map-COL.jpg"));
  cv::Mat small;
  cv::resize(photo, small, cv::Size(320, 240), 0, 0, cv::INTER_AREA);
  return small;  // 8-bit BGR
}

double mean_abs_diff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  const cv::Scalar m = cv::mean(d);
  return (m[0] + m[1] + m[2]) / a.channels();
}

std::uint8_t clamp8(double v) { return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L)); }

// YUYV 4:2:2 as a UVC camera sends it: BT.601 in limited range (V4L2's default quantisation for
// YUV: luma 16..235, chroma 16..240), luma per pixel, chroma averaged over each horizontal pair.
std::vector<std::uint8_t> to_yuyv(const cv::Mat& bgr) {
  std::vector<std::uint8_t> out;
  for (int y = 0; y < bgr.rows; ++y) {
    for (int x = 0; x < bgr.cols; x += 2) {
      double u = 0, v = 0, yy[2];
      for (int k = 0; k < 2; ++k) {
        const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x + k);
        const double r = p[2], g = p[1], b = p[0];
        yy[k] = 16 + (65.481 * r + 128.553 * g + 24.966 * b) / 255;
        u += 0.5 * (128 + (-37.797 * r - 74.203 * g + 112.0 * b) / 255);
        v += 0.5 * (128 + (112.0 * r - 93.786 * g - 18.214 * b) / 255);
      }
      out.insert(out.end(), {clamp8(yy[0]), clamp8(u), clamp8(yy[1]), clamp8(v)});
    }
  }
  return out;
}

// A colour filter mosaic: `layout` names the colours of the 2x2 block at (0,0) row by row.
std::vector<std::uint8_t> mosaic(const cv::Mat& bgr, const std::string& layout) {
  auto channel = [](char c) { return c == 'B' ? 0 : c == 'G' ? 1 : 2; };
  std::vector<std::uint8_t> out;
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x)
      out.push_back(bgr.at<cv::Vec3b>(y, x)[channel(layout[(y % 2) * 2 + (x % 2)])]);
  return out;
}

TEST(PixelConvert, GreyAndSixteenBitAreCopiedExactlyHonouringStride) {
  const cv::Mat grey = [] {
    cv::Mat g;
    cv::cvtColor(scene(), g, cv::COLOR_BGR2GRAY);
    return g;
  }();
  std::vector<std::uint8_t> padded;  // rows padded to 336 bytes, as drivers align them
  for (int y = 0; y < grey.rows; ++y) {
    padded.insert(padded.end(), grey.ptr<std::uint8_t>(y), grey.ptr<std::uint8_t>(y) + grey.cols);
    padded.insert(padded.end(), 16, 0xAB);
  }
  const cv::Mat out = convert_buffer(PixelFormat::mono8, padded.data(), padded.size(), 320, 240, 336);
  EXPECT_EQ(cv::norm(out, grey, cv::NORM_INF), 0);

  cv::Mat wide;
  grey.convertTo(wide, CV_16U, 257);
  const cv::Mat out16 = convert_buffer(PixelFormat::mono16, wide.data, wide.total() * 2, 320, 240);
  ASSERT_EQ(out16.type(), CV_16UC1);
  EXPECT_EQ(cv::norm(out16, wide, cv::NORM_INF), 0);
}

TEST(PixelConvert, Rgb24IsSwappedToBgrExactly) {
  const cv::Mat bgr = scene();
  std::vector<std::uint8_t> rgb;
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
      rgb.insert(rgb.end(), {p[2], p[1], p[0]});
    }
  EXPECT_EQ(cv::norm(convert_buffer(PixelFormat::rgb8, rgb.data(), rgb.size(), 320, 240), bgr, cv::NORM_INF), 0);
}

TEST(PixelConvert, YuyvComesBackWithinChromaSubsamplingError) {
  const cv::Mat bgr = scene();
  const auto yuyv = to_yuyv(bgr);
  const cv::Mat out = convert_buffer(PixelFormat::yuyv, yuyv.data(), yuyv.size(), 320, 240);
  ASSERT_EQ(out.type(), CV_8UC3);
  // Halving chroma resolution on a photo costs a few levels on average; swapped U/V or a wrong
  // matrix costs tens.
  EXPECT_LT(mean_abs_diff(out, bgr), 4.0);
  cv::Mat swapped = out.clone();
  cv::cvtColor(out, swapped, cv::COLOR_BGR2RGB);
  EXPECT_GT(mean_abs_diff(swapped, bgr), 10.0);  // the photo is colourful enough to tell
}

TEST(PixelConvert, EveryBayerLayoutDemosaicsToTheRightColours) {
  const cv::Mat bgr = scene();
  const std::pair<PixelFormat, std::string> layouts[] = {{PixelFormat::bayer_rg8, "RGGB"},
                                                          {PixelFormat::bayer_gr8, "GRBG"},
                                                          {PixelFormat::bayer_gb8, "GBRG"},
                                                          {PixelFormat::bayer_bg8, "BGGR"}};
  for (const auto& [format, layout] : layouts) {
    const auto raw = mosaic(bgr, layout);
    const cv::Mat out = convert_buffer(format, raw.data(), raw.size(), 320, 240);
    // Bilinear demosaicing of a photo: a few levels; a wrong phase swaps red and blue (tens).
    EXPECT_LT(mean_abs_diff(out, bgr), 8.0) << layout;
    // On a flat colour the interior must come back exactly.
    const cv::Mat flat(16, 16, CV_8UC3, cv::Scalar(30, 120, 220));
    const auto flat_raw = mosaic(flat, layout);
    const cv::Mat flat_out = convert_buffer(format, flat_raw.data(), flat_raw.size(), 16, 16);
    EXPECT_EQ(cv::norm(flat_out(cv::Rect(2, 2, 12, 12)), flat(cv::Rect(2, 2, 12, 12)), cv::NORM_INF), 0) << layout;
  }
}

TEST(PixelConvert, MjpegDecodesAndDamagedJpegIsAnIncompleteFrame) {
  const cv::Mat bgr = scene();
  std::vector<std::uint8_t> jpeg;
  cv::imencode(".jpg", bgr, jpeg, {cv::IMWRITE_JPEG_QUALITY, 95});
  const cv::Mat out = convert_buffer(PixelFormat::mjpeg, jpeg.data(), jpeg.size(), 320, 240);
  EXPECT_GT(cv::PSNR(out, bgr), 35.0);  // quality 95 JPEG of a photo
  auto expect_incomplete = [](auto&& call) {
    try {
      call();
      ADD_FAILURE() << "accepted a damaged buffer";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::incomplete_frame) << e.what();
    }
  };
  expect_incomplete([&] { convert_buffer(PixelFormat::mjpeg, jpeg.data(), 100, 320, 240, 0, "v4l2:///dev/video0"); });
  expect_incomplete([&] { convert_buffer(PixelFormat::mjpeg, jpeg.data(), jpeg.size(), 640, 480); });
  expect_incomplete([&] { convert_buffer(PixelFormat::yuyv, jpeg.data(), 1000, 320, 240); });
  expect_incomplete([&] { convert_buffer(PixelFormat::mono8, nullptr, 0, 320, 240); });
}

// The encoder (pixel_encode.h), what the fake GigE server sends: a Bayer mosaic is checked pixel
// by pixel against the independent mosaic() above and on a known pattern (a red, a green and a
// blue patch, whose filters show where GenICam puts each colour), and every format comes back
// through the decoder.
const std::pair<PixelFormat, std::string> kBayerLayouts[] = {{PixelFormat::bayer_rg8, "RGGB"},
                                                              {PixelFormat::bayer_gr8, "GRBG"},
                                                              {PixelFormat::bayer_gb8, "GBRG"},
                                                              {PixelFormat::bayer_bg8, "BGGR"}};

TEST(PixelEncode, BayerMosaicsPutEachColourUnderItsGenicamFilter) {
  const cv::Mat bgr = scene();
  for (const auto& [format, layout] : kBayerLayouts) {
    const cv::Mat raw = encode_image(bgr, format);
    ASSERT_EQ(raw.type(), CV_8UC1) << layout;
    const auto expected = mosaic(bgr, layout);
    EXPECT_EQ(cv::norm(raw, cv::Mat(bgr.rows, bgr.cols, CV_8UC1, const_cast<std::uint8_t*>(expected.data())),
                       cv::NORM_INF),
              0)
        << layout;
    // A pure red 2x2 block lights only the R filter, pure blue only the B filter.
    const std::pair<cv::Scalar, char> patches[] = {{cv::Scalar(0, 0, 255), 'R'}, {cv::Scalar(255, 0, 0), 'B'}};
    for (const auto& [colour, letter] : patches) {
      const cv::Mat patch = encode_image(cv::Mat(2, 2, CV_8UC3, colour), format);
      for (int k = 0; k < 4; ++k)
        EXPECT_EQ(patch.at<std::uint8_t>(k / 2, k % 2), layout[k] == letter ? 255 : 0) << layout << " filter " << k;
    }
  }
}

TEST(PixelEncode, EveryFormatComesBackThroughTheDecoder) {
  const cv::Mat bgr = scene();
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  auto decode = [](const cv::Mat& raw, PixelFormat format) {
    return convert_buffer(format, raw.data, raw.total() * raw.elemSize(), raw.cols, raw.rows);
  };
  EXPECT_EQ(cv::norm(decode(encode_image(bgr, PixelFormat::rgb8), PixelFormat::rgb8), bgr, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(decode(encode_image(bgr, PixelFormat::bgr8), PixelFormat::bgr8), bgr, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(decode(encode_image(bgr, PixelFormat::mono8), PixelFormat::mono8), grey, cv::NORM_INF), 0);
  cv::Mat wide;
  grey.convertTo(wide, CV_16U, 257);
  EXPECT_EQ(cv::norm(encode_image(grey, PixelFormat::mono16), wide, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(encode_image(wide, PixelFormat::mono8), grey, cv::NORM_INF), 0);
  for (const auto& [format, layout] : kBayerLayouts) {
    // Same tolerance as the decoder's own Bayer test above: bilinear demosaicing of a photo.
    EXPECT_LT(mean_abs_diff(decode(encode_image(bgr, format), format), bgr), 8.0) << layout;
    // A grey source goes out as the same grey under every filter: the mosaic is the image itself.
    EXPECT_EQ(cv::norm(encode_image(grey, format), grey, cv::NORM_INF), 0) << layout;
  }
  EXPECT_THROW(encode_image(bgr, PixelFormat::yuyv), Error);
  EXPECT_THROW(encode_image(cv::Mat(4, 4, CV_32FC1, cv::Scalar(0)), PixelFormat::mono8), Error);
  EXPECT_FALSE(can_encode(PixelFormat::mjpeg));
  EXPECT_TRUE(can_encode(PixelFormat::bayer_gb8));
}

}  // namespace
}  // namespace facecap::devices
