#include "facecap/calib/views.h"

#include <algorithm>

#include "facecap/core/error.h"
#include "facecap/core/image_io.h"
#include "facecap/core/progress.h"

namespace facecap::calib {
namespace {

bool is_image_name(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".tif" || ext == ".tiff" || ext == ".bmp" ||
         ext == ".pgm";
}

}  // namespace

std::vector<std::filesystem::path> collect_images(const std::vector<std::string>& inputs) {
  std::vector<std::filesystem::path> out;
  for (const std::string& input : inputs) {
    const std::filesystem::path p(input);
    std::error_code ec;
    if (std::filesystem::is_directory(p, ec)) {
      std::vector<std::filesystem::path> found;
      for (const auto& entry : std::filesystem::directory_iterator(p, ec))
        if (entry.is_regular_file() && is_image_name(entry.path())) found.push_back(entry.path());
      if (found.empty()) throw Error(ErrorKind::malformed, input, "folder holds no image (.png, .jpg, .tif, ...)");
      std::sort(found.begin(), found.end());
      out.insert(out.end(), found.begin(), found.end());
    } else if (std::filesystem::exists(p, ec)) {
      out.push_back(p);
    } else {
      throw Error(ErrorKind::file_not_found, input, "no such file or folder");
    }
  }
  return out;
}

DetectedViews detect_views(const BoardSpec& board, const std::vector<std::filesystem::path>& images,
                           const BoardDetectorOptions& options) {
  DetectedViews out;
  BoardDetector detector(board, options);
  Progress progress("detecting " + std::string(to_string(board.type)), images.size());
  for (const auto& path : images) {
    const cv::Mat image = read_image(path);
    if (out.views.empty()) {
      out.width = image.cols;
      out.height = image.rows;
    } else if (image.cols != out.width || image.rows != out.height) {
      throw Error(ErrorKind::inconsistent, path.string(),
                  "image is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) + " but " +
                      out.views.front().name + " is " + std::to_string(out.width) + "x" + std::to_string(out.height));
    }
    out.views.push_back({path.string(), detector.detect(image)});
    progress.step();
  }
  progress.done();
  return out;
}

}  // namespace facecap::calib
