#include "facecap/sim/rig_model.h"

#include <Eigen/Geometry>

#include "facecap/core/error.h"
#include "facecap/core/look_at.h"

namespace facecap::sim {

bool SimRigOptions::IsValid(std::string* error) const {
  std::string why;
  auto size_ok = [](int w, int h) { return w >= 16 && h >= 16 && w <= 8192 && h <= 8192; };
  if (!size_ok(photo_width, photo_height) || !size_ok(range_width, range_height) ||
      !size_ok(projector_width, projector_height))
    why = "image sizes must be 16..8192 pixels";
  else if (!(photo_focal_px > 0 && range_focal_px > 0 && projector_focal_px > 0))
    why = "focal lengths must be positive";
  else if (!(subject_distance_m >= 0.2 && subject_distance_m <= 5)) why = "subject distance must be 0.2..5 m";
  else if (!(projector_baseline_m > 0.02 && projector_baseline_m < 2)) why = "projector baseline must be 0.02..2 m";
  if (error) *error = why;
  return why.empty();
}

void SimRigOptions::set_camera_size(int width, int height) {
  photo_focal_px *= static_cast<double>(width) / photo_width;
  range_focal_px *= static_cast<double>(width) / range_width;
  photo_width = range_width = width;
  photo_height = range_height = height;
}

namespace {

CameraModel model(int w, int h, double f, double cx_off, double cy_off, double k1, double k2, double p1, double p2,
                  double k3) {
  // The principal point sits a few pixels off centre and fy differs slightly from fx, as in any
  // real camera, so a calibration that assumes otherwise is caught.
  const double s = w / 1280.0;
  return CameraModel(w, h, {f, f * 1.0008, (w - 1) / 2.0 + cx_off * s, (h - 1) / 2.0 + cy_off * s, k1, k2, p1, p2, k3});
}

}  // namespace

Rig make_sim_rig(const SimRigOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw Error(ErrorKind::usage, "sim rig", why);
  const Eigen::Vector3d target(0, 0, o.subject_distance_m);
  Rig rig;
  RigDevice photo{"photo", DeviceKind::camera,
                  model(o.photo_width, o.photo_height, o.photo_focal_px, 6.5, -4.0, -0.09, 0.14, 0.0004, -0.0003, 0.0),
                  Rigid3d::identity(), {}, {}, {}};
  const Eigen::Vector3d range_pos(o.range_camera_offset_m, 0.035, 0.005);
  RigDevice range{"range_camera", DeviceKind::camera,
                  model(o.range_width, o.range_height, o.range_focal_px, -5.0, 7.5, -0.12, 0.19, -0.0005, 0.0004, 0.0),
                  looking_at(range_pos, target), {}, {}, {}};
  const Eigen::Vector3d proj_pos = range_pos + Eigen::Vector3d(-o.projector_baseline_m, 0.01, 0.01);
  // A projector's lens is offset upwards (cy near the bottom edge) so the image throws above the
  // axis as a table projector does; here modestly, so the face stays in the middle of the throw.
  const double pw = o.projector_width, ph = o.projector_height;
  RigDevice projector{"range_projector", DeviceKind::projector,
                      CameraModel(o.projector_width, o.projector_height,
                                  {o.projector_focal_px, o.projector_focal_px, (pw - 1) / 2.0 + 3.0, (ph - 1) / 2.0 + 40.0,
                                   0.04, -0.02, 0.0, 0.0, 0.0}),
                      looking_at(proj_pos, target + Eigen::Vector3d(0, -0.02, 0)), {}, {}, {}};
  rig.devices = {photo, range, projector};
  rig.provenance["source"] = "facecap virtual rig (sim), true parameters";
  return rig;
}

}  // namespace facecap::sim
