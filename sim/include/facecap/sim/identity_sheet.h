#pragma once
// A contact sheet of several identities' foreheads and eyes (docs/images/identities.png): how the
// shape model and the wrinkles differ from person to person, as the photo camera sees them.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "facecap/sim/virtual_rig.h"

namespace facecap::sim {

// One tile per identity, `tile_width` pixels wide, in a row of up to four per line: the photo of
// `expression` (noise as `base` says) cropped to the brows, the eyes and the forehead above them.
cv::Mat identity_sheet(const SimOptions& base, const std::vector<int>& identities, const std::string& expression,
                       int tile_width);

}  // namespace facecap::sim
