#include "facecap/fusion/scan_alignment.h"

#include <cmath>
#include <pcl/common/transforms.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/registration/icp.h>
#include <sstream>

#include "facecap/core/error.h"
#include "facecap/structured_light/pcl_adapter.h"

namespace facecap::fusion {
namespace {

using Cloud = pcl::PointCloud<pcl::PointNormal>;

Cloud::Ptr to_cloud(const AreaPoints& a) {
  Cloud::Ptr c(new Cloud);
  c->resize(std::size_t(a.size()));
  for (long i = 0; i < a.size(); ++i) {
    pcl::PointNormal& p = (*c)[std::size_t(i)];
    p.getVector3fMap() = a.points.col(i);
    p.getNormalVector3fMap() = a.normals.col(i);
    p.curvature = 0;
  }
  return c;
}

bool usable(const pcl::PointXYZINormal& p) {
  return std::isfinite(p.x) && std::isfinite(p.normal_x) && std::isfinite(p.normal_y) && std::isfinite(p.normal_z);
}

// The inliers and residual of `source` moved by `target_from_source` against `target`.
void measure(const Cloud& source, const Cloud::Ptr& target, const Eigen::Matrix4f& target_from_source, double max_m,
             ScanAlignment& out) {
  pcl::KdTreeFLANN<pcl::PointNormal> tree;
  tree.setInputCloud(target);
  Cloud moved;
  pcl::transformPointCloudWithNormals(source, moved, target_from_source);
  std::vector<int> index(1);
  std::vector<float> d2(1);
  double sum = 0;
  out.inliers = 0;
  for (const pcl::PointNormal& p : moved) {
    if (tree.nearestKSearch(p, 1, index, d2) < 1 || d2[0] > max_m * max_m) continue;
    const pcl::PointNormal& q = (*target)[std::size_t(index[0])];
    const double e = q.getNormalVector3fMap().dot(p.getVector3fMap() - q.getVector3fMap());
    sum += e * e;
    ++out.inliers;
  }
  out.inlier_share = moved.empty() ? 0 : double(out.inliers) / double(moved.size());
  out.rms_m = out.inliers ? std::sqrt(sum / double(out.inliers)) : 0;
}

}  // namespace

AreaPoints area_points(const structured_light::RangeScan& scan, const Rigid3d& photo_from_scan, const Rig& rig,
                       const cv::Mat& mask, int stride) {
  const RigDevice& photo = rig.require("photo");
  if (!mask.empty() && (mask.cols != photo.model.width() || mask.rows != photo.model.height() || mask.type() != CV_8U))
    throw Error(ErrorKind::inconsistent, "rigid area mask", "must be 8-bit and of the photo's size");
  if (stride < 1) throw Error(ErrorKind::usage, "area points", "stride must be 1 or more");
  pcl::PointCloud<pcl::PointXYZINormal> moved;
  pcl::transformPointCloudWithNormals(structured_light::to_pcl(scan), moved, photo_from_scan.matrix().cast<float>());
  const Rigid3d camera_from_rig = photo.rig_from_device.inverse();
  std::vector<int> kept;
  for (int y = 0; y < int(moved.height); y += stride)
    for (int x = 0; x < int(moved.width); x += stride) {
      const pcl::PointXYZINormal& p = moved.at(x, y);
      if (!usable(p)) continue;
      if (!mask.empty()) {
        const auto px = photo.model.project(camera_from_rig * p.getVector3fMap().cast<double>());
        if (!px || !photo.model.in_image(*px) ||
            !mask.at<uchar>(int(std::lround(px->y())), int(std::lround(px->x()))))
          continue;
      }
      kept.push_back(y * int(moved.width) + x);
    }
  AreaPoints out;
  out.points.resize(3, Eigen::Index(kept.size()));
  out.normals.resize(3, Eigen::Index(kept.size()));
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const pcl::PointXYZINormal& p = moved[std::size_t(kept[i])];
    out.points.col(Eigen::Index(i)) = p.getVector3fMap();
    out.normals.col(Eigen::Index(i)) = p.getNormalVector3fMap();
  }
  return out;
}

bool ScanAlignmentOptions::IsValid(std::string* error) const {
  std::string why;
  if (stages_m.empty()) why = "at least one stage is needed";
  for (const double d : stages_m)
    if (!(d > 0)) why = "every stage's distance must be positive";
  if (max_iterations < 1) why = "max_iterations must be 1 or more";
  if (error) *error = why;
  return why.empty();
}

std::string ScanAlignment::FullReport() const {
  std::ostringstream o;
  o << "scan alignment: " << source_points << " -> " << target_points << " points, " << inliers << " inliers ("
    << inlier_share * 100 << " %), " << rms_m * 1000 << " mm RMS point-to-plane, "
    << (converged ? "converged" : "NOT converged") << "; motion " << target_from_source.angle() * 180 / M_PI << " deg, "
    << target_from_source.translation.norm() * 1000 << " mm\n";
  return o.str();
}

ScanAlignment align_areas(const AreaPoints& source, const AreaPoints& target, const ScanAlignmentOptions& options,
                          const Rigid3d& initial) {
  if (std::string why; !options.IsValid(&why)) throw Error(ErrorKind::usage, "scan alignment options", why);
  if (source.size() < 30 || target.size() < 30)
    throw Error(ErrorKind::malformed, "scan alignment",
                "the rigid areas hold only " + std::to_string(std::min(source.size(), target.size())) +
                    " scan points (30 needed)");
  const Cloud::Ptr src = to_cloud(source), tgt = to_cloud(target);
  pcl::IterativeClosestPointWithNormals<pcl::PointNormal, pcl::PointNormal> icp;
  icp.setInputSource(src);
  icp.setInputTarget(tgt);
  icp.setMaximumIterations(options.max_iterations);
  icp.setTransformationEpsilon(1e-12);
  icp.setEuclideanFitnessEpsilon(1e-14);
  Eigen::Matrix4f guess = initial.matrix().cast<float>();
  ScanAlignment out;
  Cloud aligned;
  for (const double d : options.stages_m) {
    icp.setMaxCorrespondenceDistance(d);
    icp.align(aligned, guess);
    guess = icp.getFinalTransformation();
  }
  out.converged = icp.hasConverged();
  const Eigen::Matrix4d m = guess.cast<double>();
  out.target_from_source = Rigid3d(Eigen::Quaterniond(Eigen::Matrix3d(m.topLeftCorner<3, 3>())), m.topRightCorner<3, 1>());
  out.source_points = source.size();
  out.target_points = target.size();
  measure(*src, tgt, guess, options.stages_m.back(), out);
  return out;
}

}  // namespace facecap::fusion
