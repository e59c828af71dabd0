#include "facecap/fusion/aligned_depth.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "facecap/blend/render/gbuffer.h"
#include "facecap/core/error.h"
#include "facecap/fusion/scan_mesh.h"

namespace facecap::fusion {
namespace {

namespace render = blend::render;

// The mesh's vertices on the photo camera's image, with 1/z (0 where the lens cannot project them).
std::vector<render::ScreenVertex> on_photo(const blend::Mesh& mesh, const RigDevice& photo, const Rigid3d& photo_from_scan) {
  const Rigid3d camera_from_scan = photo.rig_from_device.inverse() * photo_from_scan;
  const Eigen::Matrix3d r = camera_from_scan.rotation.toRotationMatrix();
  std::vector<render::ScreenVertex> screen(std::size_t(mesh.vertex_count()));
  for (int i = 0; i < mesh.vertex_count(); ++i) {
    const Eigen::Vector3d p = r * mesh.positions.col(i).cast<double>() + camera_from_scan.translation;
    double pixel[2] = {0, 0};
    const bool in_view = CameraModel::project(photo.model.params().data(), p.data(), pixel);
    screen[std::size_t(i)] = {float(pixel[0]), float(pixel[1]), in_view ? float(1.0 / p.z()) : 0.0f};
  }
  return screen;
}

// A quadric z = c0 + c1 x + c2 y + c3 x^2 + c4 xy + c5 y^2 over (x, y) relative to `origin`.
struct Quadric {
  Eigen::Matrix<double, 6, 1> c = Eigen::Matrix<double, 6, 1>::Zero();
  cv::Point2d origin;
  static Eigen::Matrix<double, 1, 6> terms(double x, double y) {
    Eigen::Matrix<double, 1, 6> t;
    t << 1, x, y, x * x, x * y, y * y;
    return t;
  }
  double at(int x, int y) const { return terms(x - origin.x, y - origin.y) * c; }
};

// The quadric through the ring's pixels and its RMS residual; nothing when the ring is too thin.
std::optional<std::pair<Quadric, double>> fit_ring(const cv::Mat& depth, const cv::Mat& ring, cv::Point offset) {
  std::vector<cv::Point> pts;
  cv::findNonZero(ring, pts);
  if (pts.size() < 12) return std::nullopt;
  Quadric q;
  q.origin = cv::Point2d(offset.x + ring.cols / 2.0, offset.y + ring.rows / 2.0);
  Eigen::MatrixXd a(pts.size(), 6);
  Eigen::VectorXd b(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const int x = pts[i].x + offset.x, y = pts[i].y + offset.y;
    a.row(Eigen::Index(i)) = Quadric::terms(x - q.origin.x, y - q.origin.y);
    b(Eigen::Index(i)) = depth.at<float>(y, x);
  }
  q.c = a.colPivHouseholderQr().solve(b);
  const double rms = std::sqrt((a * q.c - b).squaredNorm() / double(pts.size()));
  return std::make_pair(q, rms);
}

// Fills the enclosed holes whose surroundings are smooth (the criterion of aligned_depth.h).
void fill_holes(AlignedDepth& out, const AlignedDepthOptions& options) {
  cv::Mat& depth = out.depth;
  const cv::Mat holes = (depth == depth) == 0;  // NaN (OpenCV compares NaN != NaN as false)
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(holes, labels, stats, centroids, 4, CV_32S);
  const double max_area = options.max_hole_area * double(depth.total());
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, {2 * options.ring_px + 1, 2 * options.ring_px + 1});
  for (int l = 1; l < n; ++l) {
    const cv::Rect box(stats.at<int>(l, cv::CC_STAT_LEFT), stats.at<int>(l, cv::CC_STAT_TOP),
                       stats.at<int>(l, cv::CC_STAT_WIDTH), stats.at<int>(l, cv::CC_STAT_HEIGHT));
    const bool on_border = box.x == 0 || box.y == 0 || box.br().x == depth.cols || box.br().y == depth.rows;
    if (on_border) continue;  // the background around the face, not a hole
    if (double(stats.at<int>(l, cv::CC_STAT_AREA)) > max_area) {
      ++out.holes_left;
      continue;
    }
    const int r = options.ring_px;
    const cv::Rect roi = (box + cv::Size(2 * r, 2 * r) - cv::Point(r, r)) & cv::Rect(0, 0, depth.cols, depth.rows);
    const cv::Mat hole = labels(roi) == l;
    cv::Mat ring;
    cv::dilate(hole, ring, kernel);
    ring &= ~holes(roi);
    const auto fit = fit_ring(depth, ring, roi.tl());
    if (!fit || fit->second > options.max_fill_rms_m) {
      ++out.holes_left;
      continue;
    }
    for (int y = 0; y < roi.height; ++y)
      for (int x = 0; x < roi.width; ++x)
        if (hole.at<uchar>(y, x)) {
          depth.at<float>(roi.y + y, roi.x + x) = float(fit->first.at(roi.x + x, roi.y + y));
          out.filled.at<uchar>(roi.y + y, roi.x + x) = 255;
          ++out.filled_pixels;
        }
    ++out.holes_filled;
  }
}

}  // namespace

bool AlignedDepthOptions::IsValid(std::string* error) const {
  std::string why;
  if (!(max_slope > 0)) why = "max_slope must be positive";
  else if (!(max_hole_area >= 0 && max_hole_area < 1)) why = "max_hole_area must be in [0, 1)";
  else if (ring_px < 1 || ring_px > 16) why = "ring_px must be 1..16";
  else if (!(max_fill_rms_m >= 0)) why = "max_fill_rms_m must be 0 or more";
  if (error) *error = why;
  return why.empty();
}

std::string AlignedDepth::FullReport() const {
  std::ostringstream o;
  o << "aligned depth: " << covered << " photo pixels (" << filled_pixels << " filled in " << holes_filled
    << " holes; " << holes_left << " holes left)\n";
  return o.str();
}

AlignedDepth depth_in_photo(const structured_light::RangeScan& scan, const Rigid3d& photo_from_scan, const Rig& rig,
                            const AlignedDepthOptions& options) {
  if (std::string why; !options.IsValid(&why)) throw Error(ErrorKind::usage, "aligned depth options", why);
  const RigDevice& photo = rig.require("photo");
  const ScanMesh sm = scan_mesh(scan, rig.require("range_camera").model, options.max_slope);
  const render::GBuffer g = render::rasterize_gbuffer(on_photo(sm.mesh, photo, photo_from_scan), sm.mesh.triangles,
                                                      photo.model.width(), photo.model.height());
  AlignedDepth out;
  out.depth = g.depth.clone();
  out.depth.setTo(std::numeric_limits<float>::quiet_NaN(), g.triangle < 0);
  out.filled = cv::Mat(out.depth.size(), CV_8U, cv::Scalar(0));
  fill_holes(out, options);
  out.covered = long(cv::countNonZero(out.depth == out.depth));
  return out;
}

}  // namespace facecap::fusion
