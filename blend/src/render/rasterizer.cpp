#include "facecap/blend/render/rasterizer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "facecap/blend/render/gbuffer.h"
#include "facecap/core/error.h"

namespace facecap::blend::render {
namespace {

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

namespace {

void check_render_inputs(const Mesh& mesh, const cv::Mat& texture, const CameraModel& camera,
                         const RenderOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(ErrorKind::usage, "render options", why);
  if (const std::string bad = mesh.validate(); !bad.empty()) throw Error(ErrorKind::inconsistent, "mesh", bad);
  if (texture.empty() || texture.type() != CV_8UC3) throw Error(ErrorKind::inconsistent, "texture", "must be a non-empty 8-bit RGB image");
  if (const std::string bad = camera.validate(); !bad.empty()) throw Error(ErrorKind::usage, "camera", bad);
}

// The camera's parameters on a pixel grid k times finer: pixel centres map as x_k = k (x + 0.5) - 0.5.
CameraModel::Params supersampled(const CameraModel& camera, int k) {
  CameraModel::Params params = camera.params();
  params[CameraModel::kFx] *= k;
  params[CameraModel::kFy] *= k;
  params[CameraModel::kCx] = k * (params[CameraModel::kCx] + 0.5) - 0.5;
  params[CameraModel::kCy] = k * (params[CameraModel::kCy] + 0.5) - 0.5;
  return params;
}

// The mesh in the camera's frame and on its image: what the G-buffer pass and the shading need.
struct CameraView {
  std::vector<ScreenVertex> screen;
  Eigen::Matrix3Xf points;   // camera frame
  Eigen::Matrix3Xf normals;  // camera frame
};

// Projects every vertex with the full camera model (lens distortion included), so that straight
// edges are drawn between distorted corners; a vertex the model cannot project is not in view.
CameraView view_of(const Mesh& mesh, const CameraModel::Params& params, const Rigid3d& camera_from_mesh) {
  const Eigen::Matrix3f rot = camera_from_mesh.rotation.toRotationMatrix().cast<float>();
  const Eigen::Vector3f trans = camera_from_mesh.translation.cast<float>();
  const int n = mesh.vertex_count();
  CameraView view;
  view.screen.resize(static_cast<std::size_t>(n));
  if (mesh.normals.cols() == n) view.normals = rot * mesh.normals;
  else {
    compute_normals(mesh.positions, mesh.triangles, &view.normals);
    view.normals = rot * view.normals;
  }
  view.points.resize(3, n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3f p = rot * mesh.positions.col(i) + trans;
    view.points.col(i) = p;
    const double point[3] = {p.x(), p.y(), p.z()};
    double pixel[2] = {0, 0};
    const bool in_view = CameraModel::project(params.data(), point, pixel);
    view.screen[static_cast<std::size_t>(i)] = {static_cast<float>(pixel[0]), static_cast<float>(pixel[1]),
                                                in_view ? 1.0f / p.z() : 0.0f};
  }
  return view;
}

// The meshes of a scene as one: positions, normals, uvs and triangles concatenated, and for every
// triangle the mesh it came from (so that the shading picks that mesh's texture).
struct Combined {
  Mesh mesh;
  std::vector<int> owner;
};

Combined combine(std::span<const TexturedMesh> meshes) {
  Combined c;
  int vertices = 0, triangles = 0;
  bool all_normals = true;
  for (const TexturedMesh& m : meshes) {
    vertices += m.mesh->vertex_count();
    triangles += m.mesh->triangle_count();
    all_normals = all_normals && m.mesh->normals.cols() == m.mesh->vertex_count();
  }
  c.mesh.positions.resize(3, vertices);
  c.mesh.uvs.resize(2, vertices);
  c.mesh.triangles.resize(3, triangles);
  if (all_normals) c.mesh.normals.resize(3, vertices);
  c.owner.reserve(static_cast<std::size_t>(triangles));
  int v0 = 0, t0 = 0;
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const Mesh& m = *meshes[i].mesh;
    c.mesh.positions.middleCols(v0, m.vertex_count()) = m.positions;
    c.mesh.uvs.middleCols(v0, m.vertex_count()) = m.uvs;
    if (all_normals) c.mesh.normals.middleCols(v0, m.vertex_count()) = m.normals;
    c.mesh.triangles.middleCols(t0, m.triangle_count()) = m.triangles.array() + v0;
    c.owner.insert(c.owner.end(), static_cast<std::size_t>(m.triangle_count()), static_cast<int>(i));
    v0 += m.vertex_count();
    t0 += m.triangle_count();
  }
  return c;
}

// The preview's shading pass: each pixel's texture (its triangle's mesh's) sampled at the pixel's
// uv, lit (optionally) by ambient light plus a headlight along the view ray.
cv::Mat shade_preview(const GBuffer& g, const Combined& scene, const CameraView& view, std::span<const TexturedMesh> meshes,
                      const RenderOptions& options) {
  const Mesh& mesh = scene.mesh;
  cv::Mat color(g.triangle.size(), CV_8UC3, options.background);
  cv::parallel_for_(cv::Range(0, g.triangle.rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      const int* tri = g.triangle.ptr<int>(y);
      const cv::Vec3f* bary = g.bary.ptr<cv::Vec3f>(y);
      auto* out = color.ptr<cv::Vec3b>(y);
      for (int x = 0; x < g.triangle.cols; ++x) {
        if (tri[x] < 0) continue;
        const int ia = mesh.triangles(0, tri[x]), ib = mesh.triangles(1, tri[x]), ic = mesh.triangles(2, tri[x]);
        const Eigen::Vector2f uv = mix_corners<Eigen::Vector2f>(bary[x], mesh.uvs.col(ia), mesh.uvs.col(ib), mesh.uvs.col(ic));
        const cv::Mat& texture = *meshes[static_cast<std::size_t>(scene.owner[static_cast<std::size_t>(tri[x])])].texture;
        cv::Vec3f rgb = sample_bilinear(texture, uv.x(), uv.y());
        if (options.shading) {
          const Eigen::Vector3f normal =
              mix_corners<Eigen::Vector3f>(bary[x], view.normals.col(ia), view.normals.col(ib), view.normals.col(ic));
          const Eigen::Vector3f ray =
              mix_corners<Eigen::Vector3f>(bary[x], view.points.col(ia), view.points.col(ib), view.points.col(ic));
          const float lambert = std::abs(normal.normalized().dot(ray.normalized()));
          rgb *= std::min(options.ambient + options.diffuse * lambert, 1.5f);
        }
        out[x] = cv::Vec3b(cv::saturate_cast<uchar>(rgb[0]), cv::saturate_cast<uchar>(rgb[1]), cv::saturate_cast<uchar>(rgb[2]));
      }
    }
  });
  return color;
}

// Triangles seen in the G-buffer, and the pixels they cover.
void summarise(const GBuffer& g, int triangle_count, RenderSummary* summary) {
  std::vector<bool> seen(static_cast<std::size_t>(triangle_count), false);
  long covered = 0;
  for (int y = 0; y < g.triangle.rows; ++y) {
    const int* tri = g.triangle.ptr<int>(y);
    for (int x = 0; x < g.triangle.cols; ++x) {
      if (tri[x] < 0) continue;
      ++covered;
      seen[static_cast<std::size_t>(tri[x])] = true;
    }
  }
  summary->triangles_drawn = static_cast<int>(std::count(seen.begin(), seen.end(), true));
  summary->pixels_covered = covered;
}

}  // namespace

cv::Mat render_mesh(const Mesh& mesh, const cv::Mat& texture, const CameraModel& camera, const Rigid3d& camera_from_mesh,
                    const RenderOptions& options, RenderSummary* summary) {
  const TexturedMesh one{&mesh, &texture};
  return render_meshes(std::span<const TexturedMesh>(&one, 1), camera, camera_from_mesh, options, summary);
}

cv::Mat render_meshes(std::span<const TexturedMesh> meshes, const CameraModel& camera, const Rigid3d& camera_from_mesh,
                      const RenderOptions& options, RenderSummary* summary) {
  const auto start = std::chrono::steady_clock::now();
  for (const TexturedMesh& m : meshes) {
    if (!m.mesh || !m.texture) throw Error(ErrorKind::internal, "render", "a scene mesh without its mesh or texture");
    check_render_inputs(*m.mesh, *m.texture, camera, options);
  }
  const Combined scene = combine(meshes);
  const int k = options.supersample;
  const CameraView view = view_of(scene.mesh, supersampled(camera, k), camera_from_mesh);
  const GBuffer g = rasterize_gbuffer(view.screen, scene.mesh.triangles, camera.width() * k, camera.height() * k);
  const cv::Mat color = shade_preview(g, scene, view, meshes, options);
  cv::Mat out = color;
  if (k > 1) cv::resize(color, out, cv::Size(camera.width(), camera.height()), 0, 0, cv::INTER_AREA);
  if (summary) {
    summarise(g, scene.mesh.triangle_count(), summary);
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
