#pragma once
// An X server without a screen for tests of display projectors (x11://): Xvfb on a display
// number it picks itself (-displayfd), stopped (by its pid) when the object goes away.

#include <string>
#include <sys/types.h>

namespace facecap::test {

class Xvfb {
 public:
  // A 24-bit screen of width x height. display() is empty when Xvfb did not start.
  Xvfb(int width, int height);
  ~Xvfb();
  Xvfb(const Xvfb&) = delete;
  Xvfb& operator=(const Xvfb&) = delete;
  const std::string& display() const { return display_; }  // ":N"
  static bool installed();

 private:
  pid_t pid_ = -1;
  std::string display_;
};

}  // namespace facecap::test
