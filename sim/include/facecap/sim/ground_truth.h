#pragma once
// The ground truth the virtual rig writes beside its recordings, in DIR/ground_truth/
// (docs/formats.md): the true rig, board poses, and per take the true surfaces, landmarks and
// wrinkles. No production code reads these files; tests grade the pipeline against them.

#include <Eigen/Core>
#include <filesystem>
#include <string>

#include "facecap/core/rigid3.h"
#include "facecap/sim/subject.h"
#include "facecap/sim/virtual_rig.h"

namespace facecap::sim {

// A triangle mesh in rig coordinates as binary PLY (metres): one column per vertex and triangle.
void write_surface_ply(const std::filesystem::path& path, const Eigen::Matrix3Xf& rig_positions,
                       const Eigen::Matrix3Xi& triangles);

// A board pose file (facecap-board-pose, OpenCV YAML holding rig_from_board).
std::string format_board_pose(const Rigid3d& rig_from_board);

// The head pose file (facecap-head-pose, JSON): rig_from_head at the photo's and the scan's
// instants, each as a row-major rotation matrix and a translation in metres.
std::string format_head_pose(const Rigid3d& at_photo, const Rigid3d& at_scan);

// The subject file (facecap-sim-subject, JSON): the subject's identity and its proportions
// (identity.h) measured on its neutral face's true landmarks, with their adult ranges.
std::string format_subject_truth(const Subject& subject);

// One take of the subject in `face`, its head at `at_photo` when the photo was taken and at
// `at_scan` during the scan, with the surfaces the cameras saw at those instants
// (Subject::surface of `face` at each pose): writes DIR/surface.ply, surface_scan.ply,
// landmarks.json, wrinkles.json and head_pose.json.
void write_take_truth(VirtualRig& rig, const FaceState& face, const Rigid3d& at_photo, const Rigid3d& at_scan,
                      const Surface& photo_surface, const Surface& scan_surface, const std::filesystem::path& dir);

}  // namespace facecap::sim
