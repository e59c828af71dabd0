#pragma once
// A picture to judge the virtual subject by.

#include <opencv2/core.hpp>

#include "facecap/sim/virtual_rig.h"

namespace facecap::sim {

// The neutral, the base faces and the visemes as the photo camera sees them (face crops,
// labelled), and one Gray-code frame on the face as the range camera sees it. `tile_width` px per
// face (8-bit BGR). Does not take ownership of the rig.
cv::Mat contact_sheet(VirtualRig& rig, int tile_width);

}  // namespace facecap::sim
