#pragma once
// Image files: 8- and 16-bit PNG (1, 3 or 4 channels), 32-bit float TIFF (depth, decoded maps,
// NaN where there is no value), and reading anything else OpenCV decodes (JPEG photos, PPM).
// Colour images are in OpenCV's BGR(A) channel order in memory.

#include <filesystem>
#include <opencv2/core.hpp>

namespace facecap {

// Decodes an image file as stored (bit depth and channels unchanged).
// Throws facecap::Error: file_not_found, malformed (truncated, not an image).
cv::Mat read_image(const std::filesystem::path& path);

// Encodes by extension (.png, .tif/.tiff; .jpg for previews) and writes atomically.
// Throws facecap::Error: usage (an extension or pixel type the format cannot hold), io.
void write_image(const std::filesystem::path& path, const cv::Mat& image);

}  // namespace facecap
