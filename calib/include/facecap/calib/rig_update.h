#pragma once
// Writing calibration results into rig files: a camera solved alone replaces (or adds) its device
// in an existing rig and keeps the others; sigmas the data could not determine are left out (a rig
// file holds only finite figures, docs/formats.md); provenance says when and from what.

#include <filesystem>
#include <string>

#include "facecap/calib/camera_calibration.h"
#include "facecap/core/rig.h"

namespace facecap::calib {

// The rig at `path` when there is one (its devices are kept), else an empty rig. Throws what
// read_rig_file throws for a file that is there but unreadable.
Rig rig_to_update(const std::filesystem::path& path);

// Makes `name` a camera with the solved intrinsics, sigmas and RMS of `solved`, adding it when the
// rig has none of that name. Returns it.
RigDevice& set_camera(Rig& rig, const std::string& name, const CameraCalibrationSummary& solved);

// Drops every device's params_stddev / pose_stddev that holds a non-finite figure.
void drop_undetermined_sigmas(Rig& rig);

// Sets provenance solved_at (UTC now, ISO 8601) and solved_by.
void stamp_provenance(Rig& rig, const std::string& solved_by);

}  // namespace facecap::calib
