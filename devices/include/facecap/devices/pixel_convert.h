#pragma once
// Raw device buffers to the Frame image convention (frame.h): mono8/mono16 stay one channel,
// everything with colour becomes CV_8UC3 BGR. Shared by the Aravis and V4L2 backends, and by
// anything that replays raw buffers, so every backend decodes a given format the same way.

#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

#include "facecap/devices/frame.h"

namespace facecap::devices {

// Bytes one tightly packed row of `width` pixels takes; 0 for compressed formats (mjpeg).
std::size_t packed_row_bytes(PixelFormat format, int width) noexcept;

// Decodes one buffer. `stride` is the distance between rows in bytes (0: tightly packed).
// Always returns a new image that owns its pixels (the device buffer can be recycled at once).
// Throws facecap::Error (incomplete_frame) naming `device` when the buffer is shorter than the
// image needs, a JPEG does not decode, or it decodes to another size than width x height.
cv::Mat convert_buffer(PixelFormat format, const std::uint8_t* data, std::size_t size, int width, int height,
                       std::size_t stride = 0, const std::string& device = {});

}  // namespace facecap::devices
