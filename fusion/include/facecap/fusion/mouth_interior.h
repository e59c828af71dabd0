#pragma once
// The mouth interior behind the standard wireframe's open lips: a dark cavity attached to the
// inner lip margin (the "mouth" boundary loop) and reaching back into the head, and the upper and
// lower teeth as curved strips along a dental arch, and a tongue behind the lower teeth, one textured mesh ("mouth") with one placement
// per target, so that an open viseme shows teeth and a dark mouth instead of a hole.
//
// Everything is laid out in the mouth's frame on the neutral (MouthFrame): the cavity's first ring
// is the lip margin itself, its later rings blend from the margin's shape into an ellipse about
// the frame's axis and close behind it; the teeth follow a parabolic arch behind the lips. Per
// target, the upper half (upper teeth, the cavity's roof) moves with the head, the lower half
// (lower teeth, tongue, the cavity's floor) with the jaw (take_motion.h), and the cavity's first rings
// with the target's lip margin, so the cavity stays sealed to the lips however the mouth opens.
//
// Texture atlas (one image): the left half the cavity (u round the margin, v into the mouth: dark
// red at the lips to near black at the back) beside a narrow column for the tongue, the right half the teeth (upper above, lower below:
// u along the arch, v from root to edge), drawn procedurally: enamel with dark gaps between the
// teeth at typical adult widths, scalloped gums, darker towards the back of the mouth.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "facecap/blend/part.h"
#include "facecap/fusion/take_motion.h"
#include "facecap/fusion/wireframe.h"

namespace facecap::fusion {

struct MouthInteriorOptions {
  int texture_size = 512;          // texels on a side of the atlas
  double cavity_depth_m = 0.045;   // from the lip margin to the back of the cavity
  bool IsValid(std::string* error) const;
};

// The mouth on one fit: origin at the inner lip margin's centroid, `right` from the inner right
// mouth corner (iBUG 60) towards the left one (64), `forward` out of the face (the direction the
// lips face: the mean outward normal of the mouth region, made perpendicular to `right`),
// `down` = right x forward.
struct MouthFrame {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d right = Eigen::Vector3d::UnitX();
  Eigen::Vector3d down = Eigen::Vector3d::UnitY();
  Eigen::Vector3d forward = -Eigen::Vector3d::UnitZ();
  double width = 0;  // between the inner corners, metres
};

// Throws facecap::Error (inconsistent) for positions of another vertex count than the wireframe's.
MouthFrame mouth_frame(const StandardWireframe& wireframe, const Eigen::Matrix3Xf& positions);

// Where each piece's vertices lie in the part's mesh: the cavity from 0, then the upper teeth, the
// lower teeth and the tongue, up to `end`.
struct MouthLayout {
  int upper_teeth = 0, lower_teeth = 0, tongue = 0, end = 0;
};
MouthLayout mouth_layout(const StandardWireframe& wireframe);

// The part "mouth" for the `neutral` fit and one placement per `targets` entry (`motions[i]` is
// take_motion of targets[i]). Deterministic. Throws facecap::Error: usage (invalid options),
// inconsistent (positions of another vertex count, motions not one per target).
blend::Part make_mouth_interior(const StandardWireframe& wireframe, const Eigen::Matrix3Xf& neutral,
                                const std::vector<Eigen::Matrix3Xf>& targets, const std::vector<TakeMotion>& motions,
                                const MouthInteriorOptions& options = {});

}  // namespace facecap::fusion
