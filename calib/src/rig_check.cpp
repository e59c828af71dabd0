#include "format_number.h"
#include "facecap/calib/rig_check.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <optional>
#include <opencv2/calib3d.hpp>
#include <sstream>

#include "facecap/core/error.h"
#include "facecap/core/opencv_camera.h"
#include "internal/board_corner_index.h"

namespace facecap::calib {
namespace {

using detail::fmt;

}  // namespace

bool RigCheckOptions::IsValid(std::string* error) const {
  std::string why;
  if (!(max_reprojection_px > 0)) why = "max_reprojection_px must be positive";
  else if (!(max_range_mm > 0)) why = "max_range_mm must be positive";
  if (error) *error = why;
  return why.empty();
}

namespace {

using detail::BoardCornerIndex;

// Every observation a device made must be of the rig's size for that device. Throws
// facecap::Error (inconsistent).
void check_observation_sizes(const std::string& pose_name, const BoardObservation* const obs[3],
                             const RigDevice* const devices[3]) {
  for (int d = 0; d < 3; ++d) {
    if (obs[d]->size() > 0 && (obs[d]->image_width != devices[d]->model.width() ||
                               obs[d]->image_height != devices[d]->model.height()))
      throw Error(ErrorKind::inconsistent, pose_name + " " + devices[d]->name,
                  "image is " + std::to_string(obs[d]->image_width) + "x" + std::to_string(obs[d]->image_height) +
                      " but the rig's " + devices[d]->name + " is " + std::to_string(devices[d]->model.width()) +
                      "x" + std::to_string(devices[d]->model.height()));
  }
}

// The board's pose from the photo's corners alone (PnP with the rig's photo intrinsics), or
// nothing when the photo saw fewer than 6 corners or PnP fails.
std::optional<Rigid3d> photo_from_board(const BoardObservation& photo, const CameraModel& model,
                                        const BoardCornerIndex& board_index) {
  std::vector<cv::Point3f> object;
  std::vector<cv::Point2f> image;
  for (const detail::SeenCorner& c : board_index.seen_in(photo)) {
    object.emplace_back(static_cast<float>(c.board.x()), static_cast<float>(c.board.y()), 0.f);
    image.emplace_back(static_cast<float>(c.pixel.x()), static_cast<float>(c.pixel.y()));
  }
  cv::Mat rvec, tvec;
  if (!(object.size() >= 6 && cv::solvePnP(object, image, opencv_camera_matrix(model), opencv_distortion(model), rvec, tvec)))
    return std::nullopt;
  return from_opencv_pose(rvec, tvec);
}

// One device's corners at one pose predicted through the rig and compared with what it saw;
// returns their RMS (NaN when it saw none).
double check_reprojection(const BoardObservation& obs, const RigDevice& device, const Rigid3d& rig_from_board,
                          const BoardCornerIndex& board_index, int pose, DeviceCheck* out) {
  const Rigid3d device_from_board = device.rig_from_device.inverse() * rig_from_board;
  double sum = 0;
  int n = 0;
  for (const detail::SeenCorner& c : board_index.seen_in(obs)) {
    const auto predicted = device.model.project(device_from_board * c.board);
    if (!predicted) continue;
    const Eigen::Vector2d res = c.pixel - *predicted;
    out->residuals.push_back({pose, c.pixel, res});
    sum += res.squaredNorm();
    ++n;
  }
  return n ? std::sqrt(sum / n) : std::numeric_limits<double>::quiet_NaN();
}

// Range finder triangulation: closest point of the range camera's and the projector's rays, for
// every corner both saw, against the corner posed from the photo (mm).
void check_range(const BoardObservation& camera_obs, const BoardObservation& projector_obs, const RigDevice& camera,
                 const RigDevice& projector, const Rigid3d& rig_from_board, const BoardCornerIndex& board_index,
                 std::vector<double>* errors_mm) {
  std::map<int, Eigen::Vector2d> projector_pixel;
  for (size_t i = 0; i < projector_obs.size(); ++i) projector_pixel[projector_obs.ids[i]] = projector_obs.pixels[i];
  for (size_t i = 0; i < camera_obs.size(); ++i) {
    const auto pp = projector_pixel.find(camera_obs.ids[i]);
    const Eigen::Vector3d* board_point = board_index.find(camera_obs.ids[i]);
    if (pp == projector_pixel.end() || !board_point) continue;
    const auto rc = camera.model.unproject(camera_obs.pixels[i]);
    const auto rp = projector.model.unproject(pp->second);
    if (!rc || !rp) continue;
    const Eigen::Vector3d o1 = camera.rig_from_device.translation, o2 = projector.rig_from_device.translation;
    const Eigen::Vector3d d1 = (camera.rig_from_device.rotation * *rc).normalized();
    const Eigen::Vector3d d2 = (projector.rig_from_device.rotation * *rp).normalized();
    const Eigen::Vector3d w = o1 - o2;
    const double b = d1.dot(d2), dd = d1.dot(w), e = d2.dot(w), denom = 1 - b * b;
    if (denom < 1e-9) continue;  // parallel rays
    const double s1 = (b * e - dd) / denom, s2 = (e - b * dd) / denom;
    const Eigen::Vector3d x = 0.5 * ((o1 + s1 * d1) + (o2 + s2 * d2));
    errors_mm->push_back((x - rig_from_board * *board_point).norm() * 1000);
  }
}

// The RMS figures, and the verdict against the options' tolerances (the first failure found).
void summarise(const RigCheckOptions& options, RigCheckSummary& out) {
  for (auto& d : out.devices) {
    double sum = 0;
    for (const auto& r : d.residuals) sum += r.residual.squaredNorm();
    d.rms_px = d.residuals.empty() ? 0 : std::sqrt(sum / static_cast<double>(d.residuals.size()));
  }
  double sum = 0;
  for (double e : out.range_errors_mm) {
    sum += e * e;
    out.range_max_mm = std::max(out.range_max_mm, e);
  }
  out.range_rms_mm = out.range_errors_mm.empty() ? 0 : std::sqrt(sum / static_cast<double>(out.range_errors_mm.size()));
  out.passed = true;
  int checked = 0;
  for (bool c : out.pose_checked) checked += c ? 1 : 0;
  if (checked == 0) {
    out.passed = false;
    out.failure = "the photo camera did not see the board in any capture";
  }
  for (const auto& d : out.devices)
    if (out.passed && d.rms_px > options.max_reprojection_px) {
      out.passed = false;
      out.failure = d.name + " reprojection RMS " + fmt(d.rms_px, 3) + " px is over the tolerance " +
                    fmt(options.max_reprojection_px, 3) + " px";
    }
  if (out.passed && out.range_errors_mm.empty()) {
    out.passed = false;
    out.failure = "the range finder triangulated no board corner";
  }
  if (out.passed && out.range_rms_mm > options.max_range_mm) {
    out.passed = false;
    out.failure = "range-vs-photo RMS " + fmt(out.range_rms_mm, 3) + " mm is over the tolerance " +
                  fmt(options.max_range_mm, 3) + " mm";
  }
}

}  // namespace

RigCheckSummary check_rig(const BoardSpec& board, const Rig& rig, const std::vector<std::string>& pose_names,
                          const std::vector<PoseObservations>& poses, const RigCheckOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(ErrorKind::usage, "rig check options", why);
  if (pose_names.size() != poses.size())
    throw Error(ErrorKind::inconsistent, "rig check", std::to_string(pose_names.size()) + " pose names for " +
                                                          std::to_string(poses.size()) + " poses");
  const RigDevice* devices[3] = {&rig.require("photo"), &rig.require("range_camera"), &rig.require("range_projector")};
  const BoardCornerIndex board_index(board);

  RigCheckSummary out;
  out.pose_names = pose_names;
  for (const RigDevice* d : devices)
    out.devices.push_back({d->name, d->model.width(), d->model.height(), {}, {}, 0});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (size_t p = 0; p < poses.size(); ++p) {
    const BoardObservation* obs[3] = {&poses[p].photo, &poses[p].range_camera, &poses[p].range_projector};
    check_observation_sizes(pose_names[p], obs, devices);
    const std::optional<Rigid3d> posed = photo_from_board(*obs[0], devices[0]->model, board_index);
    out.pose_checked.push_back(posed.has_value());
    if (!posed) {
      for (auto& d : out.devices) d.pose_rms_px.push_back(nan);
      continue;
    }
    const Rigid3d rig_from_board = devices[0]->rig_from_device * *posed;
    for (int d = 0; d < 3; ++d)
      out.devices[static_cast<size_t>(d)].pose_rms_px.push_back(check_reprojection(
          *obs[d], *devices[d], rig_from_board, board_index, static_cast<int>(p), &out.devices[static_cast<size_t>(d)]));
    check_range(*obs[1], *obs[2], *devices[1], *devices[2], rig_from_board, board_index, &out.range_errors_mm);
  }
  summarise(options, out);
  return out;
}

std::string RigCheckSummary::FullReport() const {
  std::ostringstream s;
  s << "Rig check over " << pose_names.size() << " capture(s): " << (passed ? "passed" : "FAILED: " + failure) << "\n";
  for (const auto& d : devices)
    s << "  " << d.name << ": reprojection RMS " << fmt(d.rms_px, 3) << " px over " << d.residuals.size() << " corners\n";
  s << "  range vs photo: " << range_errors_mm.size() << " corners, RMS " << fmt(range_rms_mm, 3) << " mm, max "
    << fmt(range_max_mm, 3) << " mm\n";
  return s.str();
}

}  // namespace facecap::calib
