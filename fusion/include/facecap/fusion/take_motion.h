#pragma once
// How the head and the jaw moved between the neutral's fit and a target's (both in the standard
// wireframe's topology): what the parts beside the face follow. The head's motion is the rigid
// motion of the wireframe's rigid regions (forehead and nose bridge); the jaw's that of the chin
// region (below the lower lip), fitted alike. Both take points of the neutral's frame to the
// target's, so a target that moved the whole head moves the jaw with it.

#include <Eigen/Core>

#include "facecap/core/rigid3.h"
#include "facecap/fusion/wireframe.h"

namespace facecap::fusion {

struct TakeMotion {
  Rigid3d target_from_neutral_head;
  Rigid3d target_from_neutral_jaw;
};

// Throws facecap::Error (inconsistent) for positions of another vertex count than the wireframe's.
TakeMotion take_motion(const StandardWireframe& wireframe, const Eigen::Matrix3Xf& neutral, const Eigen::Matrix3Xf& target);

}  // namespace facecap::fusion
