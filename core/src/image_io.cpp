#include "facecap/core/image_io.h"

#include <algorithm>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "facecap/core/error.h"
#include "facecap/core/file_io.h"

namespace facecap {
namespace {

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// A PNG's IEND chunk is its last 12 bytes. libpng decodes a truncated file without complaint up to
// where the data stops, so without this check a cut-off frame would read as a darker image.
bool png_is_complete(const std::string& bytes) {
  static const unsigned char kIend[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
  if (bytes.size() < 8 + 12) return false;
  return std::equal(std::begin(kIend), std::end(kIend),
                    reinterpret_cast<const unsigned char*>(bytes.data() + bytes.size() - 12));
}

bool is_png(const std::string& bytes) {
  return bytes.size() >= 8 && static_cast<unsigned char>(bytes[0]) == 0x89 && bytes.compare(1, 3, "PNG") == 0;
}

}  // namespace

cv::Mat read_image(const std::filesystem::path& path) {
  const std::string bytes = read_file(path);
  if (bytes.empty()) throw Error(ErrorKind::malformed, path.string(), "is empty, not an image");
  if (is_png(bytes) && !png_is_complete(bytes)) {
    throw Error(ErrorKind::malformed, path.string(), "PNG file is truncated (no IEND chunk at its end)");
  }
  cv::Mat image;
  try {
    const cv::Mat buffer(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data()));
    image = cv::imdecode(buffer, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw Error(ErrorKind::malformed, path.string(), "cannot decode image: " + e.msg);
  }
  if (image.empty()) throw Error(ErrorKind::malformed, path.string(), "is not an image OpenCV can decode");
  return image;
}

void write_image(const std::filesystem::path& path, const cv::Mat& image) {
  if (image.empty()) throw Error(ErrorKind::internal, path.string(), "refusing to write an empty image");
  const std::string ext = lower_extension(path);
  const int depth = image.depth();
  const int channels = image.channels();
  if (ext == ".png") {
    if ((depth != CV_8U && depth != CV_16U) || (channels != 1 && channels != 3 && channels != 4)) {
      throw Error(ErrorKind::usage, path.string(), "PNG holds 8- or 16-bit images with 1, 3 or 4 channels");
    }
  } else if (ext == ".tif" || ext == ".tiff") {
    if (depth != CV_8U && depth != CV_16U && depth != CV_32F) {
      throw Error(ErrorKind::usage, path.string(), "TIFF output holds 8-bit, 16-bit or 32-bit float images");
    }
  } else if (ext == ".jpg" || ext == ".jpeg") {
    if (depth != CV_8U || (channels != 1 && channels != 3)) {
      throw Error(ErrorKind::usage, path.string(), "JPEG holds 8-bit grey or colour images");
    }
  } else {
    throw Error(ErrorKind::usage, path.string(), "unknown image extension '" + ext + "' (use .png, .tiff or .jpg)");
  }
  std::vector<uchar> encoded;
  std::vector<int> options;
  if (ext == ".png") options = {cv::IMWRITE_PNG_COMPRESSION, 3};
  if (ext == ".jpg" || ext == ".jpeg") options = {cv::IMWRITE_JPEG_QUALITY, 95};
  bool ok = false;
  try {
    ok = cv::imencode(ext, image, encoded, options);
  } catch (const cv::Exception& e) {
    throw Error(ErrorKind::io, path.string(), "cannot encode image: " + e.msg);
  }
  if (!ok) throw Error(ErrorKind::io, path.string(), "cannot encode image");
  write_file_atomic(path, std::string_view(reinterpret_cast<const char*>(encoded.data()), encoded.size()));
}

}  // namespace facecap
