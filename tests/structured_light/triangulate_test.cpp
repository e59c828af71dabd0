// Triangulation, exact on synthetic correspondences made with the camera model: a known plane and a
// known sphere seen by a distorted range camera and lit by a distorted projector. And the PLY file,
// read back with PCL.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <pcl/io/ply_io.h>

#include "facecap/core/error.h"
#include "facecap/core/look_at.h"
#include "facecap/structured_light/pcl_adapter.h"
#include "facecap/structured_light/triangulate.h"
#include "test_support.h"

namespace sl = facecap::structured_light;
using facecap::CameraModel;
using facecap::Rigid3d;
using facecap::test::thrown_kind;

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// A rig like a face rig: range camera 0.12 m left of the rig origin, projector 0.13 m right, both
// toed in towards 0.7 m, with real-looking lens distortion on both.
sl::RangeGeometry test_geometry() {
  auto toward = [](const Eigen::Vector3d& position) { return facecap::looking_at(position, {0, 0, 0.7}); };
  return {CameraModel(320, 256, {550, 550, 160.3, 127.8, -0.1, 0.15, 0.0005, -0.0003, 0}),
          CameraModel(1024, 768, {1900, 1900, 511.5, 700.0, 0.02, -0.01, 0, 0, 0}), toward({-0.12, 0, 0}),
          toward({0.13, 0.02, 0})};
}

// A surface in the range camera's frame: depth t along ray d, or nothing.
using Surface = std::function<std::optional<double>(const Eigen::Vector3d& d)>;

// The decoded maps a perfect decoder would give: for every camera pixel, the projector pixel that
// lights the surface point it sees.
sl::Decoded correspondences(const sl::RangeGeometry& g, const Surface& surface, cv::Mat* true_depth) {
  sl::Decoded d;
  const cv::Size size(g.camera.width(), g.camera.height());
  d.column.create(size, CV_32FC1);
  d.row.create(size, CV_32FC1);
  d.confidence = cv::Mat(size, CV_32FC1, cv::Scalar(1));
  d.white = cv::Mat(size, CV_8UC1, cv::Scalar(200));
  d.mask = cv::Mat(size, CV_8UC1, cv::Scalar(0));
  *true_depth = cv::Mat(size, CV_32FC1, cv::Scalar(kNaN));
  d.summary.projector_width = g.projector.width();
  d.summary.projector_height = g.projector.height();
  const Rigid3d projector_from_camera = g.rig_from_projector.inverse() * g.rig_from_camera;
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      d.column.at<float>(y, x) = d.row.at<float>(y, x) = kNaN;
      const auto ray = g.camera.unproject({double(x), double(y)});
      if (!ray) continue;
      const auto t = surface(*ray);
      if (!t) continue;
      const Eigen::Vector3d p = *ray * *t;
      const auto pix = g.projector.project(projector_from_camera * p);
      if (!pix || !g.projector.in_image(*pix)) continue;
      d.column.at<float>(y, x) = float(pix->x());
      d.row.at<float>(y, x) = float(pix->y());
      d.mask.at<uchar>(y, x) = 255;
      true_depth->at<float>(y, x) = float(p.z());
    }
  return d;
}

// The plane z = 0.7 m in the rig frame, expressed for rays in the camera frame.
Surface rig_plane(const sl::RangeGeometry& g, double z) {
  return [g, z](const Eigen::Vector3d& d) -> std::optional<double> {
    const Eigen::Matrix3d R = g.rig_from_camera.rotation.toRotationMatrix();
    const double denom = (R * d).z();
    if (std::abs(denom) < 1e-9) return std::nullopt;
    const double t = (z - g.rig_from_camera.translation.z()) / denom;
    return t > 0 ? std::optional<double>(t) : std::nullopt;
  };
}

// A sphere of radius r centred at c (rig frame): the nearer intersection.
Surface rig_sphere(const sl::RangeGeometry& g, const Eigen::Vector3d& c, double r) {
  return [g, c, r](const Eigen::Vector3d& d) -> std::optional<double> {
    const Eigen::Vector3d o = g.rig_from_camera.translation;
    const Eigen::Vector3d dir = g.rig_from_camera.rotation * d;
    const double a = dir.dot(dir), b = 2 * dir.dot(o - c), cc = (o - c).squaredNorm() - r * r;
    const double disc = b * b - 4 * a * cc;
    if (disc < 0) return std::nullopt;
    const double t = (-b - std::sqrt(disc)) / (2 * a);
    return t > 0 ? std::optional<double>(t) : std::nullopt;
  };
}

struct DepthError {
  double max = 0;
  long compared = 0, missing = 0;
};

DepthError compare(const cv::Mat& truth, const cv::Mat& depth) {
  DepthError e;
  for (int y = 0; y < truth.rows; ++y)
    for (int x = 0; x < truth.cols; ++x) {
      const float t = truth.at<float>(y, x), d = depth.at<float>(y, x);
      if (std::isnan(t)) continue;
      if (std::isnan(d)) {
        ++e.missing;
        continue;
      }
      ++e.compared;
      e.max = std::max(e.max, double(std::abs(d - t)));
    }
  return e;
}

}  // namespace

// Exact correspondences give exact depth: the only error left is the float32 storage of the
// projector coordinates (~6e-5 px at column 1000, about 1e-7 m here), so 2 µm is a tight bound; no
// point may be lost.
TEST(Triangulate, PlaneAndSphereAreExactBothWays) {
  const sl::RangeGeometry g = test_geometry();
  const std::vector<std::pair<std::string, Surface>> surfaces = {
      {"plane", rig_plane(g, 0.7)}, {"sphere", rig_sphere(g, Eigen::Vector3d(0.01, -0.02, 0.72), 0.09)}};
  for (const auto& [name, surface] : surfaces) {
    cv::Mat truth;
    const sl::Decoded d = correspondences(g, surface, &truth);
    for (auto method : {sl::TriangulationMethod::ray_plane, sl::TriangulationMethod::ray_ray}) {
      sl::TriangulationOptions o;
      o.method = method;
      const sl::RangeScan scan = sl::triangulate(d, g, o);
      const DepthError e = compare(truth, scan.depth);
      EXPECT_GT(e.compared, 5000) << name;
      EXPECT_EQ(e.missing, 0) << name << "\n" << scan.summary.FullReport();
      EXPECT_LT(e.max, 2e-6) << name << " method " << int(method);
      EXPECT_EQ(scan.summary.method, method);
    }
  }
}

// The plane's normals are the plane's normal (0, 0, -1 in the rig frame, facing the cameras), and
// the sphere's point away from its centre. On the 90 mm sphere one camera pixel spans about 0.8 deg
// of arc, and the camera's uneven sampling of the curved surface makes central differences lean by
// a fraction of that: 1 deg allowed on the sphere, 0.5 deg on the plane (exact up to float noise).
TEST(Triangulate, NormalsFaceTheCamera) {
  const sl::RangeGeometry g = test_geometry();
  cv::Mat truth;
  const sl::RangeScan plane = sl::triangulate(correspondences(g, rig_plane(g, 0.7), &truth), g);
  const Eigen::Vector3d c(0.01, -0.02, 0.72);
  const sl::RangeScan sphere = sl::triangulate(correspondences(g, rig_sphere(g, c, 0.09), &truth), g);
  long n = 0;
  double worst_plane = 0, worst_sphere = 0;
  for (int y = 2; y < 254; y += 3)
    for (int x = 2; x < 318; x += 3) {
      const cv::Vec3f np = plane.normal.at<cv::Vec3f>(y, x);
      if (!std::isnan(np[0])) {
        worst_plane = std::max(worst_plane, std::acos(std::min(1.0, -double(np[2]))));
        ++n;
      }
      const cv::Vec3f ns = sphere.normal.at<cv::Vec3f>(y, x);
      const cv::Vec3f ps = sphere.xyz.at<cv::Vec3f>(y, x);
      // Away from the silhouette, where one-sided differences take over.
      if (std::isnan(ns[0]) || std::isnan(ps[0])) continue;
      const Eigen::Vector3d out = (Eigen::Vector3d(ps[0], ps[1], ps[2]) - c).normalized();
      if (out.z() > -0.5) continue;
      worst_sphere = std::max(worst_sphere, std::acos(std::min(1.0, out.dot(Eigen::Vector3d(ns[0], ns[1], ns[2])))));
    }
  EXPECT_GT(n, 1000);
  EXPECT_LT(worst_plane * 180 / M_PI, 0.5);
  EXPECT_LT(worst_sphere * 180 / M_PI, 1.0);
}

// A row that disagrees with its column (a decoding error) is rejected; small disagreement is kept.
TEST(Triangulate, RejectsColumnRowDisagreement) {
  const sl::RangeGeometry g = test_geometry();
  cv::Mat truth;
  sl::Decoded d = correspondences(g, rig_plane(g, 0.7), &truth);
  long corrupted = 0;
  for (int y = 0; y < d.row.rows; y += 7)
    for (int x = 0; x < d.row.cols; x += 5)
      if (!std::isnan(d.row.at<float>(y, x))) {
        d.row.at<float>(y, x) += 8.0f;  // eight projector rows off: a wrong Gray bit
        ++corrupted;
      }
  for (auto method : {sl::TriangulationMethod::ray_plane, sl::TriangulationMethod::ray_ray}) {
    sl::TriangulationOptions o;
    o.method = method;
    const sl::RangeScan scan = sl::triangulate(d, g, o);
    EXPECT_EQ(scan.summary.rejected_disagreement, corrupted) << int(method);
    EXPECT_EQ(scan.summary.triangulated, scan.summary.decoded - corrupted);
  }
}

TEST(Triangulate, RefusesMismatchedGeometry) {
  const sl::RangeGeometry g = test_geometry();
  cv::Mat truth;
  sl::Decoded d = correspondences(g, rig_plane(g, 0.7), &truth);
  d.summary.projector_width = 800;
  EXPECT_EQ(thrown_kind([&] { sl::triangulate(d, g); }), facecap::ErrorKind::inconsistent);
  sl::TriangulationOptions o;
  o.min_depth_m = -1;
  EXPECT_EQ(thrown_kind([&] { sl::triangulate(correspondences(g, rig_plane(g, 0.7), &truth), g, o); }),
            facecap::ErrorKind::usage);
}

// Decoded maps a caller assembles by hand that disagree with each other are refused by kind, not
// read out of bounds.
TEST(Triangulate, RefusesDecodedMapsThatDisagree) {
  const sl::RangeGeometry g = test_geometry();
  cv::Mat truth;
  const sl::Decoded good = correspondences(g, rig_plane(g, 0.7), &truth);
  const auto kind_with = [&](const std::function<void(sl::Decoded&)>& spoil) {
    sl::Decoded d = good;
    spoil(d);
    return thrown_kind([&] { sl::triangulate(d, g); });
  };
  EXPECT_EQ(kind_with([](sl::Decoded& d) { d.row = cv::Mat(); }), facecap::ErrorKind::inconsistent);
  EXPECT_EQ(kind_with([](sl::Decoded& d) { d.confidence = d.confidence(cv::Rect(0, 0, 10, 10)).clone(); }),
            facecap::ErrorKind::inconsistent);
  EXPECT_EQ(kind_with([](sl::Decoded& d) { d.column.convertTo(d.column, CV_64F); }), facecap::ErrorKind::inconsistent);
  EXPECT_EQ(kind_with([](sl::Decoded& d) { d.white = cv::Mat(); }), facecap::ErrorKind::inconsistent);
  EXPECT_EQ(kind_with([](sl::Decoded&) {}), std::nullopt);
}

// The PLY file as PCL reads it: every point with its intensity and normal, identical to the scan.
TEST(Triangulate, PlyReadsBackWithPcl) {
  const sl::RangeGeometry g = test_geometry();
  cv::Mat truth;
  const sl::RangeScan scan =
      sl::triangulate(correspondences(g, rig_sphere(g, Eigen::Vector3d(0, 0, 0.7), 0.1), &truth), g);
  facecap::test::ScratchDir dir("sl_ply");
  const long written = sl::write_ply(scan, dir / "points.ply");
  pcl::PointCloud<pcl::PointXYZINormal> cloud;
  ASSERT_EQ(pcl::io::loadPLYFile(dir.path() / "points.ply", cloud), 0);
  ASSERT_EQ(static_cast<long>(cloud.size()), written);
  EXPECT_GT(written, 3000);
  // The organised adapter cloud holds the same points in raster order (skipping NaN).
  const auto organised = sl::to_pcl(scan);
  EXPECT_EQ(organised.width, 320u);
  EXPECT_EQ(organised.height, 256u);
  std::size_t k = 0;
  for (const auto& p : organised) {
    if (std::isnan(p.x) || std::isnan(p.normal_x)) continue;
    ASSERT_LT(k, cloud.size());
    const auto& q = cloud[k++];
    EXPECT_EQ(p.x, q.x);
    EXPECT_EQ(p.z, q.z);
    EXPECT_EQ(p.intensity, q.intensity);
    EXPECT_EQ(p.normal_x, q.normal_x);
    EXPECT_EQ(p.normal_z, q.normal_z);
  }
  EXPECT_EQ(k, cloud.size());
}

// The two tests after triangulation (triangulate.h). A 3x3 block of pixels decoded 100 projector
// columns off (a carried code beside an occlusion: centimetres off the plane) is all rejected by
// the surface-support test (9 of 49 neighbours agree with each). The fringe-compression test takes
// the pixels whose +-4 px baseline ends in the block (the code jumps by 100 px over 8 camera px:
// 12.5 px per px, past a limit of 8 -- this coarse 320-px test camera sees ~3 projector px per
// camera px on the plane itself) and nothing further away.
TEST(Triangulate, FringeAndSupportTestsRejectAFragment) {
  const sl::RangeGeometry g = test_geometry();
  cv::Mat truth;
  sl::Decoded d = correspondences(g, rig_plane(g, 0.7), &truth);
  d.row.setTo(cv::Scalar(kNaN));  // columns only: the column/row check would catch the block first
  const int bx = 150, by = 120;
  for (int y = by; y < by + 3; ++y)
    for (int x = bx; x < bx + 3; ++x) {
      ASSERT_FALSE(std::isnan(d.column.at<float>(y, x)));
      d.column.at<float>(y, x) += 100.0f;
    }
  auto block_rejected = [&](const sl::RangeScan& scan) {
    for (int y = by; y < by + 3; ++y)
      for (int x = bx; x < bx + 3; ++x)
        if (!std::isnan(scan.depth.at<float>(y, x))) return false;
    return true;
  };
  sl::TriangulationOptions support;
  support.method = sl::TriangulationMethod::ray_plane;
  support.min_support_fraction = 0.5;
  const sl::RangeScan s = sl::triangulate(d, g, support);
  EXPECT_TRUE(block_rejected(s));
  EXPECT_GE(s.summary.rejected_unsupported, 9);
  EXPECT_LT(s.summary.rejected_unsupported, 9 + 20) << "only the block (and a few image corners) may go";

  sl::TriangulationOptions fringe;
  fringe.method = sl::TriangulationMethod::ray_plane;
  fringe.max_column_span_px = 8;
  const sl::RangeScan f = sl::triangulate(d, g, fringe);
  EXPECT_TRUE(std::isnan(f.depth.at<float>(by + 1, bx - 4)));
  EXPECT_TRUE(std::isnan(f.depth.at<float>(by + 1, bx + 6)));
  EXPECT_GT(f.summary.rejected_fringe_span, 9);
  for (int y = 0; y < truth.rows; ++y)
    for (int x = 0; x < truth.cols; ++x) {
      const bool far = x < bx - 5 || x > bx + 7 || y < by - 5 || y > by + 7;
      if (far && !std::isnan(truth.at<float>(y, x))) {
        ASSERT_FALSE(std::isnan(f.depth.at<float>(y, x))) << x << "," << y;
      }
    }
  std::string why;
  support.min_support_fraction = 1.5;
  EXPECT_FALSE(support.IsValid(&why));
}
