#include "facecap/fusion/scan_mesh.h"

#include <cmath>

#include "facecap/core/error.h"

namespace facecap::fusion {

namespace {

// Whether the surface is continuous between pixels a and b (`pixels_apart` of separation).
bool joined(float da, float db, double pixels_apart, double max_slope, double focal) {
  const double footprint = 0.5 * double(da + db) / focal;
  return std::abs(double(da - db)) <= max_slope * footprint * pixels_apart;
}

}  // namespace

ScanMesh scan_mesh(const structured_light::RangeScan& scan, const CameraModel& range_camera, double max_slope) {
  if (!(max_slope > 0)) throw Error(ErrorKind::usage, "scan mesh", "max_slope must be positive");
  const int w = scan.depth.cols, h = scan.depth.rows;
  ScanMesh out;
  std::vector<int> vertex(std::size_t(w) * std::size_t(h), -1);
  std::vector<Eigen::Vector3f> positions;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!std::isfinite(scan.depth.at<float>(y, x))) continue;
      const cv::Vec3f& p = scan.xyz.at<cv::Vec3f>(y, x);
      vertex[std::size_t(y) * std::size_t(w) + std::size_t(x)] = int(positions.size());
      positions.emplace_back(p[0], p[1], p[2]);
      out.pixel.push_back(y * w + x);
    }
  const double focal = 0.5 * (range_camera.fx() + range_camera.fy());
  std::vector<Eigen::Vector3i> triangles;
  auto add = [&](int a, int b, int c) {  // pixel indices; a-b and b-c one apart, a-c diagonal
    const int va = vertex[std::size_t(a)], vb = vertex[std::size_t(b)], vc = vertex[std::size_t(c)];
    if (va < 0 || vb < 0 || vc < 0) return;
    const float* d = scan.depth.ptr<float>();
    if (joined(d[a], d[b], 1, max_slope, focal) && joined(d[b], d[c], 1, max_slope, focal) &&
        joined(d[a], d[c], std::sqrt(2.0), max_slope, focal))
      triangles.emplace_back(va, vb, vc);
    else
      ++out.dropped_triangles;
  };
  for (int y = 0; y + 1 < h; ++y)
    for (int x = 0; x + 1 < w; ++x) {
      const int p00 = y * w + x, p10 = p00 + 1, p01 = p00 + w, p11 = p01 + 1;
      add(p00, p10, p11);
      add(p11, p01, p00);
    }
  out.mesh.positions.resize(3, Eigen::Index(positions.size()));
  for (std::size_t i = 0; i < positions.size(); ++i) out.mesh.positions.col(Eigen::Index(i)) = positions[i];
  out.mesh.triangles.resize(3, Eigen::Index(triangles.size()));
  for (std::size_t i = 0; i < triangles.size(); ++i) out.mesh.triangles.col(Eigen::Index(i)) = triangles[i];
  return out;
}

}  // namespace facecap::fusion
