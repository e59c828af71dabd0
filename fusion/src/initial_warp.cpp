#include "facecap/fusion/initial_warp.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include <Eigen/Geometry>

#include "facecap/core/error.h"
#include "mesh_laplacian.h"
#include "thin_plate_spline.h"

namespace facecap::fusion {
namespace {

double median(std::vector<double> values) {
  std::nth_element(values.begin(), values.begin() + static_cast<long>(values.size() / 2), values.end());
  return values[values.size() / 2];
}

// The 2D warp from the template's frontal projection (x, y) to undistorted normalised image
// coordinates (x/z, y/z): a similarity through the landmarks, then a thin-plate spline that takes
// them onto the landmarks exactly. `scale` is the similarity's (normalised units per template metre).
struct FrontalWarp {
  Eigen::Matrix3d similarity;  // homogeneous 2D
  std::optional<ThinPlateSpline> spline;
  double scale = 0;
  Eigen::Vector2d operator()(const Eigen::Vector2d& template_xy) const {
    const Eigen::Vector2d p = (similarity * template_xy.homogeneous()).hnormalized();
    return (*spline)(p);
  }
};

// The least-squares similarity (rotation, uniform scale, shift) taking `from` onto `to`, in closed
// form: with both centred, the scaled rotation is [a -b; b a] with a, b the dot and cross sums
// over the squared norm of `from`.
Eigen::Matrix3d similarity_2d(const std::vector<Eigen::Vector2d>& from, const std::vector<Eigen::Vector2d>& to) {
  Eigen::Vector2d from_mean = Eigen::Vector2d::Zero(), to_mean = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < from.size(); ++i) from_mean += from[i], to_mean += to[i];
  from_mean /= static_cast<double>(from.size());
  to_mean /= static_cast<double>(to.size());
  double dot = 0, cross = 0, norm = 0;
  for (std::size_t i = 0; i < from.size(); ++i) {
    const Eigen::Vector2d p = from[i] - from_mean, q = to[i] - to_mean;
    dot += p.dot(q);
    cross += p.x() * q.y() - p.y() * q.x();
    norm += p.squaredNorm();
  }
  Eigen::Matrix2d scaled_rotation;
  scaled_rotation << dot / norm, -cross / norm, cross / norm, dot / norm;
  Eigen::Matrix3d similarity = Eigen::Matrix3d::Identity();
  similarity.topLeftCorner<2, 2>() = scaled_rotation;
  similarity.topRightCorner<2, 1>() = to_mean - scaled_rotation * from_mean;
  return similarity;
}

FrontalWarp fit_frontal_warp(const StandardWireframe& wireframe, const PhotoLandmarks& landmarks, const CameraModel& camera) {
  std::vector<Eigen::Vector2d> sources, targets;
  for (int i = 0; i < 68; ++i) {
    if (!landmarks.valid[i]) continue;
    const auto normalised = camera.undistort(landmarks.pixels[i]);
    if (!normalised) continue;
    sources.push_back(wireframe.mesh.positions.col(wireframe.ibug68[i]).head<2>().cast<double>());
    targets.push_back(*normalised);
  }
  if (sources.size() < 6)
    throw Error(ErrorKind::inconsistent, "landmarks", std::to_string(sources.size()) +
                                                          " valid landmarks inside the lens model's range; the fit needs at least 6");
  FrontalWarp warp;
  warp.similarity = similarity_2d(sources, targets);
  warp.scale = std::sqrt(std::abs(warp.similarity.topLeftCorner<2, 2>().determinant()));
  std::vector<Eigen::Vector2d> moved(sources.size());
  for (std::size_t i = 0; i < sources.size(); ++i) moved[i] = (warp.similarity * sources[i].homogeneous()).hnormalized();
  warp.spline.emplace(moved, targets, 0.0);
  return warp;
}

}  // namespace

InitialWarp initial_warp(const StandardWireframe& wireframe, const PhotoLandmarks& landmarks, const RangeSurface& range,
                         double max_template_depth_gap_m, double max_depth_step_m) {
  const CameraModel& camera = range.camera();
  const FrontalWarp warp = fit_frontal_warp(wireframe, landmarks, camera);
  const int n = wireframe.vertex_count();
  const Eigen::Matrix3Xd tmpl = wireframe.mesh.positions.cast<double>();

  // Each vertex's ray and the scan's point along it.
  std::vector<Eigen::Vector3d> rays(n);
  std::vector<std::optional<SurfaceSample>> samples(n);
  std::vector<double> depths;
  for (int i = 0; i < n; ++i) {
    rays[i] = warp(tmpl.col(i).head<2>()).homogeneous();
    if (const auto pixel = camera.project(rays[i])) samples[i] = range.sample(*pixel, max_depth_step_m);
    if (samples[i]) depths.push_back(samples[i]->point.z());
  }
  if (depths.empty())
    throw Error(ErrorKind::malformed, "range surface", "no vertex of the landmarks' warp meets the scan");

  // The template's depth, scaled to the face: a template metre spans `scale` normalised units at
  // the face's distance, so it is scale * distance metres on the face.
  InitialWarp result;
  result.template_scale = warp.scale * median(depths);
  const double k = result.template_scale;
  std::vector<double> offsets;
  for (int i = 0; i < n; ++i)
    if (samples[i]) offsets.push_back(samples[i]->point.z() - k * tmpl(2, i));
  const double typical_offset = median(offsets);

  Eigen::VectorXd offset = Eigen::VectorXd::Constant(n, typical_offset);
  std::vector<bool> known(n, false);
  for (int i = 0; i < n; ++i) {
    if (!samples[i]) continue;
    const double d = samples[i]->point.z() - k * tmpl(2, i);
    if (std::abs(d - typical_offset) > max_template_depth_gap_m) continue;
    offset[i] = d;
    known[i] = true;
  }
  const auto neighbours = vertex_neighbours(wireframe.mesh.triangles, n);
  const Eigen::VectorXd filled = harmonic_fill(offset, known, neighbours);

  result.positions.resize(3, n);
  result.sources.assign(n, VertexSource::interpolated);
  for (int i = 0; i < n; ++i) {
    if (known[i]) {
      result.positions.col(i) = samples[i]->point;
      result.sources[i] = VertexSource::scan;
    } else {
      result.positions.col(i) = rays[i] * (k * tmpl(2, i) + filled[i]);
    }
  }
  return result;
}

}  // namespace facecap::fusion
