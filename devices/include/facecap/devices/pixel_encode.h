#pragma once
// Images to raw device buffers: what a camera of a given pixel format would send for a scene, the
// inverse of convert_buffer (pixel_convert.h). For anything that stands in for a camera, such as
// the fake GigE server (fake_gige_server.h), so that a client's demosaicing and channel order are
// exercised as a real colour camera would exercise them.

#include <opencv2/core.hpp>

#include "facecap/devices/frame.h"

namespace facecap::devices {

// `image` is CV_8UC1, CV_16UC1 or CV_8UC3 (BGR, frame.h's convention). Returns the format's packed
// rows as an image of the same size that owns its pixels: mono8 and the Bayer formats CV_8UC1
// (a Bayer mosaic keeps, at each pixel, the channel its filter passes: bayer_rg8 has R at (0,0),
// G at (1,0) and (0,1), B at (1,1), GenICam's naming), mono16 CV_16UC1 (little-endian), rgb8 and
// bgr8 CV_8UC3 in that byte order. Grey becomes colour by repeating it, colour grey by BT.601 luma,
// 8 bits 16 by x257 and 16 bits 8 by /257. Throws facecap::Error (unsupported_setting) for yuyv,
// mjpeg or another image type.
cv::Mat encode_image(const cv::Mat& image, PixelFormat format);

// Whether encode_image() takes `format`: all but yuyv and mjpeg.
bool can_encode(PixelFormat format) noexcept;

}  // namespace facecap::devices
