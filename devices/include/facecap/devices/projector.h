#pragma once
// The projector interface: a device that lights the scene with an image (a display projector, a
// DLP pattern-sequence projector over USB, the virtual rig's projector).
//
// Ownership and threads as for Camera (camera.h).

#include <chrono>
#include <opencv2/core.hpp>
#include <string>

namespace facecap::devices {

struct ProjectorInfo {
  std::string uri;
  std::string model;
  int width = 0;
  int height = 0;
  // How long after show() returns the pattern is steady on the scene (display lag, DMD load).
  std::chrono::microseconds settle{0};
};

class Projector {
 public:
  virtual ~Projector() = default;
  virtual ProjectorInfo info() const = 0;
  // Shows an 8-bit grey image of exactly the projector's size, pixel for pixel (no scaling, no
  // colour management). `pattern_index` is recorded by cameras that expose while it is lit.
  // Returns once the pattern is on (settle included).
  virtual void show(const cv::Mat& pattern, int pattern_index) = 0;
  // The pattern index currently lit, -1 for none.
  virtual int current_pattern() const = 0;
  virtual void blank() = 0;
};

}  // namespace facecap::devices
