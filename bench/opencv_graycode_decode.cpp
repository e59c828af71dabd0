// OpenCV's own Gray-code decoding as a whole process: the peer that bench/decode_vs_opencv.sh times
// `facecap decode` against (docs/development.md, "Benchmarks").
//
//   opencv_graycode_decode FOLDER PROJECTOR_WIDTH PROJECTOR_HEIGHT
//
// Reads every PNG of FOLDER in file-name order with cv::imread, as OpenCV's GrayCodePattern layout
// (the pattern/inverse pairs, then white, then black: procam-graycode's capture_0), then asks
// GrayCodePattern::getProjPixel for every camera pixel that OpenCV's shadow mask keeps (white minus
// black above the black threshold, as GrayCodePattern::decode computes it before it decodes). It
// prints nothing but the number of pixels decoded, so that no part of the work can be left out.
// The thresholds are those the capture's own calibration decoded with (black 40, white 5).
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/structured_light.hpp>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

constexpr int kBlackThreshold = 40;
constexpr int kWhiteThreshold = 5;

std::vector<cv::Mat> read_frames(const fs::path& folder) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.is_regular_file() && entry.path().extension() == ".png") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  std::vector<cv::Mat> frames;
  for (const fs::path& file : files) {
    frames.push_back(cv::imread(file.string(), cv::IMREAD_GRAYSCALE));
    if (frames.back().empty()) throw std::runtime_error(file.string() + ": cannot read the image");
  }
  return frames;
}

long decoded_pixels(const std::vector<cv::Mat>& frames, cv::Size projector) {
  cv::structured_light::GrayCodePattern::Params params;
  params.width = projector.width;
  params.height = projector.height;
  const cv::Ptr<cv::structured_light::GrayCodePattern> graycode = cv::structured_light::GrayCodePattern::create(params);
  graycode->setBlackThreshold(kBlackThreshold);
  graycode->setWhiteThreshold(kWhiteThreshold);
  const std::size_t patterns = graycode->getNumberOfPatternImages();
  if (frames.size() != patterns + 2)
    throw std::runtime_error(std::to_string(frames.size()) + " images, but the layout has " +
                             std::to_string(patterns) + " patterns, white and black");
  const std::vector<cv::Mat> pattern_frames(frames.begin(), frames.begin() + static_cast<long>(patterns));
  const cv::Mat& white = frames[patterns];
  const cv::Mat& black = frames[patterns + 1];
  long decoded = 0;
  cv::Point projector_pixel;
  for (int y = 0; y < white.rows; ++y)
    for (int x = 0; x < white.cols; ++x) {
      if (std::abs(int(white.at<uchar>(y, x)) - int(black.at<uchar>(y, x))) <= kBlackThreshold) continue;
      if (!graycode->getProjPixel(pattern_frames, x, y, projector_pixel)) ++decoded;  // true = error
    }
  return decoded;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: opencv_graycode_decode FOLDER PROJECTOR_WIDTH PROJECTOR_HEIGHT\n";
    return 2;
  }
  try {
    const cv::Size projector(std::stoi(argv[2]), std::stoi(argv[3]));
    std::cout << decoded_pixels(read_frames(argv[1]), projector) << "\n";
  } catch (const std::exception& e) {
    std::cerr << "opencv_graycode_decode: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
