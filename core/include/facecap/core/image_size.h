#pragma once
// Image and projector sizes written as WxH ("1024x768"): the one parser behind every flag and
// device-URI parameter that takes one, so that they accept the same text and refuse it alike.

#include <opencv2/core/types.hpp>
#include <string>

namespace facecap {

// Parses "WxH": two decimal integers joined by a lower-case x, nothing before, between or after,
// each side from min_side to max_side pixels. Throws facecap::Error (usage) naming `subject`
// (the flag or device URI) and the text, as docs/errors.md asks of caller input.
cv::Size parse_image_size(const std::string& text, const std::string& subject, int min_side, int max_side);

}  // namespace facecap
