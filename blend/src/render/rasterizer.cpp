#include "facecap/blend/render/rasterizer.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "facecap/core/error.h"

namespace facecap::blend::render {
namespace {

struct ScreenVertex {
  float x, y;      // pixel (supersampled)
  float inv_z;     // 1 / depth
  bool valid;      // in front of the lens
};

cv::Vec3f sample_bilinear(const cv::Mat& texture, float u, float v) {
  const float px = std::clamp(u * static_cast<float>(texture.cols) - 0.5f, 0.0f, static_cast<float>(texture.cols - 1));
  const float py = std::clamp(v * static_cast<float>(texture.rows) - 0.5f, 0.0f, static_cast<float>(texture.rows - 1));
  const int x0 = std::min(static_cast<int>(px), texture.cols - 2 < 0 ? 0 : texture.cols - 2);
  const int y0 = std::min(static_cast<int>(py), texture.rows - 2 < 0 ? 0 : texture.rows - 2);
  const int x1 = std::min(x0 + 1, texture.cols - 1), y1 = std::min(y0 + 1, texture.rows - 1);
  const float wx = px - static_cast<float>(x0), wy = py - static_cast<float>(y0);
  const auto& a = texture.at<cv::Vec3b>(y0, x0);
  const auto& b = texture.at<cv::Vec3b>(y0, x1);
  const auto& c = texture.at<cv::Vec3b>(y1, x0);
  const auto& d = texture.at<cv::Vec3b>(y1, x1);
  cv::Vec3f out;
  for (int k = 0; k < 3; ++k) {
    out[k] = (1 - wy) * ((1 - wx) * a[k] + wx * b[k]) + wy * ((1 - wx) * c[k] + wx * d[k]);
  }
  return out;
}

Eigen::Vector3f centre_of(const Mesh& mesh) {
  const Eigen::Vector3f lo = mesh.positions.rowwise().minCoeff();
  const Eigen::Vector3f hi = mesh.positions.rowwise().maxCoeff();
  return 0.5f * (lo + hi);
}

}  // namespace

bool RenderOptions::IsValid(std::string* error) const {
  std::string why;
  if (supersample < 1 || supersample > 4) why = "supersample must be 1 to 4";
  else if (!(ambient >= 0 && diffuse >= 0 && ambient + diffuse <= 4)) why = "ambient and diffuse must be non-negative";
  if (error) *error = why;
  return why.empty();
}

std::string RenderSummary::report() const {
  std::ostringstream out;
  out << triangles_drawn << " triangles, " << pixels_covered << " pixels covered in " << seconds * 1e3 << " ms";
  return out.str();
}

cv::Mat render_mesh(const Mesh& mesh, const cv::Mat& texture, const CameraModel& camera, const Rigid3d& camera_from_mesh,
                    const RenderOptions& options, RenderSummary* summary) {
  const auto start = std::chrono::steady_clock::now();
  std::string why;
  if (!options.IsValid(&why)) throw Error(ErrorKind::usage, "render options", why);
  if (const std::string bad = mesh.validate(); !bad.empty()) throw Error(ErrorKind::inconsistent, "mesh", bad);
  if (texture.empty() || texture.type() != CV_8UC3) throw Error(ErrorKind::inconsistent, "texture", "must be a non-empty 8-bit RGB image");
  if (const std::string bad = camera.validate(); !bad.empty()) throw Error(ErrorKind::usage, "camera", bad);

  const int k = options.supersample;
  const int width = camera.width() * k, height = camera.height() * k;
  // Supersampling scales the pixel grid: pixel centres map as x_k = k * (x + 0.5) - 0.5.
  CameraModel::Params params = camera.params();
  params[CameraModel::kFx] *= k;
  params[CameraModel::kFy] *= k;
  params[CameraModel::kCx] = k * (params[CameraModel::kCx] + 0.5) - 0.5;
  params[CameraModel::kCy] = k * (params[CameraModel::kCy] + 0.5) - 0.5;

  const Eigen::Matrix3f rot = camera_from_mesh.rotation.toRotationMatrix().cast<float>();
  const Eigen::Vector3f trans = camera_from_mesh.translation.cast<float>();
  const int n = mesh.vertex_count();
  std::vector<ScreenVertex> screen(static_cast<std::size_t>(n));
  Eigen::Matrix3Xf normals;
  if (mesh.normals.cols() == n) normals = rot * mesh.normals;
  else {
    compute_normals(mesh.positions, mesh.triangles, &normals);
    normals = rot * normals;
  }
  Eigen::Matrix3Xf cam_points(3, n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3f p = rot * mesh.positions.col(i) + trans;
    cam_points.col(i) = p;
    const double point[3] = {p.x(), p.y(), p.z()};
    double pixel[2] = {0, 0};
    ScreenVertex& s = screen[static_cast<std::size_t>(i)];
    s.valid = CameraModel::project(params.data(), point, pixel);
    s.x = static_cast<float>(pixel[0]);
    s.y = static_cast<float>(pixel[1]);
    s.inv_z = s.valid ? 1.0f / p.z() : 0.0f;
  }

  cv::Mat color(height, width, CV_8UC3, options.background);
  cv::Mat depth(height, width, CV_32F, cv::Scalar(0));  // 1/z; 0 = nothing drawn (far)
  int drawn = 0;
  long covered = 0;
  for (int t = 0; t < mesh.triangle_count(); ++t) {
    const int ia = mesh.triangles(0, t), ib = mesh.triangles(1, t), ic = mesh.triangles(2, t);
    const ScreenVertex& a = screen[static_cast<std::size_t>(ia)];
    const ScreenVertex& b = screen[static_cast<std::size_t>(ib)];
    const ScreenVertex& c = screen[static_cast<std::size_t>(ic)];
    if (!a.valid || !b.valid || !c.valid) continue;  // no near-plane clipping: previews see whole faces
    const float area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    if (std::abs(area) < 1e-12f) continue;
    const int x0 = std::max(0, static_cast<int>(std::ceil(std::min({a.x, b.x, c.x}))));
    const int x1 = std::min(width - 1, static_cast<int>(std::floor(std::max({a.x, b.x, c.x}))));
    const int y0 = std::max(0, static_cast<int>(std::ceil(std::min({a.y, b.y, c.y}))));
    const int y1 = std::min(height - 1, static_cast<int>(std::floor(std::max({a.y, b.y, c.y}))));
    if (x0 > x1 || y0 > y1) continue;
    const float inv_area = 1.0f / area;
    // Attributes over depth, for perspective-correct interpolation.
    const Eigen::Vector2f uv_a = mesh.uvs.col(ia) * a.inv_z, uv_b = mesh.uvs.col(ib) * b.inv_z, uv_c = mesh.uvs.col(ic) * c.inv_z;
    const Eigen::Vector3f n_a = normals.col(ia) * a.inv_z, n_b = normals.col(ib) * b.inv_z, n_c = normals.col(ic) * c.inv_z;
    const Eigen::Vector3f p_a = cam_points.col(ia) * a.inv_z, p_b = cam_points.col(ib) * b.inv_z, p_c = cam_points.col(ic) * c.inv_z;
    bool any = false;
    for (int y = y0; y <= y1; ++y) {
      float* zrow = depth.ptr<float>(y);
      auto* crow = color.ptr<cv::Vec3b>(y);
      const float py = static_cast<float>(y);
      for (int x = x0; x <= x1; ++x) {
        const float px = static_cast<float>(x);
        // Barycentric weights from edge functions (sign-independent of the winding).
        const float w_a = ((b.x - px) * (c.y - py) - (b.y - py) * (c.x - px)) * inv_area;
        const float w_b = ((c.x - px) * (a.y - py) - (c.y - py) * (a.x - px)) * inv_area;
        const float w_c = 1.0f - w_a - w_b;
        if (w_a < 0 || w_b < 0 || w_c < 0) continue;
        const float inv_z = w_a * a.inv_z + w_b * b.inv_z + w_c * c.inv_z;
        if (inv_z <= zrow[x]) continue;
        zrow[x] = inv_z;
        const float z = 1.0f / inv_z;
        const Eigen::Vector2f uv = (w_a * uv_a + w_b * uv_b + w_c * uv_c) * z;
        cv::Vec3f rgb = sample_bilinear(texture, uv.x(), uv.y());
        if (options.shading) {
          const Eigen::Vector3f nrm = (w_a * n_a + w_b * n_b + w_c * n_c).normalized();
          const Eigen::Vector3f view = ((w_a * p_a + w_b * p_b + w_c * p_c) * z).normalized();
          const float lambert = std::abs(nrm.dot(view));  // headlight: light along the view ray
          rgb *= std::min(options.ambient + options.diffuse * lambert, 1.5f);
        }
        crow[x] = cv::Vec3b(cv::saturate_cast<uchar>(rgb[0]), cv::saturate_cast<uchar>(rgb[1]), cv::saturate_cast<uchar>(rgb[2]));
        any = true;
      }
    }
    drawn += any;
  }
  covered = cv::countNonZero(depth);
  cv::Mat out;
  if (k == 1) out = color;
  else cv::resize(color, out, cv::Size(camera.width(), camera.height()), 0, 0, cv::INTER_AREA);
  if (summary) {
    summary->triangles_drawn = drawn;
    summary->pixels_covered = covered;
    summary->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return out;
}

CameraModel framing_camera(const Mesh& mesh, int width, int height, Rigid3d* camera_from_mesh) {
  const Eigen::Vector3f c = centre_of(mesh);
  float radius = 0;
  for (int i = 0; i < mesh.vertex_count(); ++i) radius = std::max(radius, (mesh.positions.col(i) - c).norm());
  radius = std::max(radius, 1e-6f);
  const double distance = 4.0 * radius;
  // The camera sits on the rig's -z side of the centre, looking along +z (as the photo camera does).
  *camera_from_mesh = Rigid3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(-c.x(), -c.y(), -c.z() + distance));
  // The focal length that puts the farthest-out vertex at 45% of the shorter side from the centre.
  double extent = 1e-9;
  for (int i = 0; i < mesh.vertex_count(); ++i) {
    const Eigen::Vector3d p = *camera_from_mesh * mesh.positions.col(i).cast<double>();
    extent = std::max({extent, std::abs(p.x() / p.z()), std::abs(p.y() / p.z())});
  }
  const double f = 0.45 * std::min(width, height) / extent;
  return CameraModel(width, height, {f, f, (width - 1) / 2.0, (height - 1) / 2.0, 0, 0, 0, 0, 0});
}

Rigid3d turntable_pose(const Mesh& mesh, const Rigid3d& camera_from_mesh, double yaw_rad) {
  const Eigen::Vector3d c = centre_of(mesh).cast<double>();
  const Eigen::Quaterniond spin(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitY()));
  // mesh' = spin (p - c) + c, then the camera.
  const Rigid3d turn(spin, c - spin * c);
  return camera_from_mesh * turn;
}

}  // namespace facecap::blend::render
