#pragma once
// tag36h11 detection with libapriltag 3.3, corners in facecap's pixel convention (the centre of
// the top-left pixel is (0, 0)) and in BoardTag's order: top-left, top-right, bottom-right,
// bottom-left of the tag as printed.

#include <Eigen/Core>
#include <array>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace facecap::calib {

struct TagDetectorOptions {
  double quad_decimate = 1.0;     // libapriltag's quad_decimate: >1 is faster, corners coarser
  double quad_sigma = 0.0;        // Gaussian blur before quad detection (pixels)
  bool refine_edges = true;       // libapriltag's edge refinement
  double decode_sharpening = 0.25;
  int max_hamming = 1;            // accept codes with at most this many corrected bits (<= 2)
  double min_decision_margin = 20;  // drop weaker decodes: they are mostly false positives
  int threads = 1;

  // True when usable; otherwise `error` (if given) says what is wrong.
  bool IsValid(std::string* error) const;
};

struct TagDetection {
  int id = 0;
  int hamming = 0;
  double decision_margin = 0;
  std::array<Eigen::Vector2d, 4> corners;  // facecap pixel convention, BoardTag order
};

// Owns one libapriltag detector. Not thread-safe: one detect() at a time per object.
class TagDetector {
 public:
  // Throws facecap::Error (usage) when the options are not valid.
  explicit TagDetector(const TagDetectorOptions& options = {});
  ~TagDetector();
  TagDetector(const TagDetector&) = delete;
  TagDetector& operator=(const TagDetector&) = delete;

  // Tags in an 8-bit grey image (a BGR, BGRA or 16-bit image is converted), sorted by id. Throws
  // facecap::Error (malformed) for another channel count.
  std::vector<TagDetection> detect(const cv::Mat& image) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Converts any image facecap reads (8/16-bit, 1/3/4 channels) to 8-bit grey.
cv::Mat to_grey8(const cv::Mat& image);

}  // namespace facecap::calib
