#include "facecap/core/image_size.h"

#include <charconv>

#include "facecap/core/error.h"

namespace facecap {
namespace {

// Reads the digits at [*p, end) as a side length; false when there are none or too many.
bool read_side(const char*& p, const char* end, int* side) {
  if (p == end || *p < '0' || *p > '9') return false;  // from_chars would take a sign
  const auto [next, ec] = std::from_chars(p, end, *side);
  if (ec != std::errc()) return false;
  p = next;
  return true;
}

}  // namespace

cv::Size parse_image_size(const std::string& text, const std::string& subject, int min_side, int max_side) {
  const char* p = text.data();
  const char* end = p + text.size();
  int width = 0, height = 0;
  const bool parsed = read_side(p, end, &width) && p != end && *p++ == 'x' && read_side(p, end, &height) && p == end;
  if (!parsed || width < min_side || height < min_side || width > max_side || height > max_side)
    throw Error(ErrorKind::usage, subject,
                "'" + text + "' is not a size WxH (such as 1024x768) with " + std::to_string(min_side) + ".." +
                    std::to_string(max_side) + " pixels a side");
  return {width, height};
}

}  // namespace facecap
