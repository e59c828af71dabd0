#include "facecap/blend/render/rasterizer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "facecap/blend/render/gbuffer.h"
#include "facecap/core/error.h"

namespace facecap::blend::render {
namespace {

// A texture as the shading pass reads it: its pixels and size, out of the cv::Mat so that the
// per-pixel loop does not chase the scene's meshes to find them.
struct TextureView {
  const uchar* data;
  std::size_t step;
  int cols, rows;
};

// A texel's three bytes as the first three of four float lanes, copied to an aligned word first:
// a texel starts at any byte, and v_load_expand_q reads a whole aligned int.
cv::v_float32x4 texel(const uchar* p) {
  alignas(4) uchar bytes[4] = {p[0], p[1], p[2], 0};
  return cv::v_cvt_f32(cv::v_reinterpret_as_s32(cv::v_load_expand_q(bytes)));
}

// The texture's colour at (u, v) (0..1 over the texture, texel centres at (i + 0.5) / size), mixed
// from the four nearest texels, the three channels in the first three lanes.
cv::v_float32x4 sample_bilinear(const TextureView& texture, float u, float v) {
  const float px = std::clamp(u * static_cast<float>(texture.cols) - 0.5f, 0.0f, static_cast<float>(texture.cols - 1));
  const float py = std::clamp(v * static_cast<float>(texture.rows) - 0.5f, 0.0f, static_cast<float>(texture.rows - 1));
  const int x0 = std::min(static_cast<int>(px), texture.cols - 2 < 0 ? 0 : texture.cols - 2);
  const int y0 = std::min(static_cast<int>(py), texture.rows - 2 < 0 ? 0 : texture.rows - 2);
  const int x1 = std::min(x0 + 1, texture.cols - 1), y1 = std::min(y0 + 1, texture.rows - 1);
  const float wx = px - static_cast<float>(x0), wy = py - static_cast<float>(y0);
  const uchar* row0 = texture.data + static_cast<std::size_t>(y0) * texture.step;
  const uchar* row1 = texture.data + static_cast<std::size_t>(y1) * texture.step;
  const cv::v_float32x4 kx0 = cv::v_setall_f32(1 - wx), kx1 = cv::v_setall_f32(wx);
  const cv::v_float32x4 top = texel(row0 + 3 * x0) * kx0 + texel(row0 + 3 * x1) * kx1;
  const cv::v_float32x4 bottom = texel(row1 + 3 * x0) * kx0 + texel(row1 + 3 * x1) * kx1;
  return top * cv::v_setall_f32(1 - wy) + bottom * cv::v_setall_f32(wy);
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
  std::vector<float> light;  // per vertex: ambient plus the headlight, the shading's factor
};

// The headlight's factor at each vertex: ambient plus diffuse times |cos| of its normal to the
// view ray, capped. Lit per vertex and interpolated over the triangle (Gouraud): the meshes the
// preview draws have triangles of a few pixels, where per-pixel lighting looks the same and costs
// a third of a frame.
std::vector<float> headlight(const Eigen::Matrix3Xf& points, const Eigen::Matrix3Xf& normals, const RenderOptions& options) {
  std::vector<float> light(static_cast<std::size_t>(points.cols()), 1.0f);
  if (!options.shading) return light;
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    const float norms = points.col(i).norm() * normals.col(i).norm();
    const float lambert = norms > 0 ? std::abs(normals.col(i).dot(points.col(i))) / norms : 0.0f;
    light[static_cast<std::size_t>(i)] = std::min(options.ambient + options.diffuse * lambert, 1.5f);
  }
  return light;
}

// Projects every vertex with the full camera model (lens distortion included), so that straight
// edges are drawn between distorted corners; a vertex the model cannot project is not in view.
CameraView view_of(const Mesh& mesh, const CameraModel::Params& params, const Rigid3d& camera_from_mesh, const RenderOptions& options) {
  const Eigen::Matrix3f rot = camera_from_mesh.rotation.toRotationMatrix().cast<float>();
  const Eigen::Vector3f trans = camera_from_mesh.translation.cast<float>();
  const int n = mesh.vertex_count();
  CameraView view;
  view.screen.resize(static_cast<std::size_t>(n));
  Eigen::Matrix3Xf normals;
  if (mesh.normals.cols() == n) normals = rot * mesh.normals;
  else {
    compute_normals(mesh.positions, mesh.triangles, &normals);
    normals = rot * normals;
  }
  Eigen::Matrix3Xf points(3, n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3f p = rot * mesh.positions.col(i) + trans;
    points.col(i) = p;
    const double point[3] = {p.x(), p.y(), p.z()};
    double pixel[2] = {0, 0};
    const bool in_view = CameraModel::project(params.data(), point, pixel);
    view.screen[static_cast<std::size_t>(i)] = {static_cast<float>(pixel[0]), static_cast<float>(pixel[1]),
                                                in_view ? 1.0f / p.z() : 0.0f};
  }
  view.light = headlight(points, normals, options);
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
// uv, times the headlight factor interpolated from the triangle's corners.
void shade_preview(const GBuffer& g, const Combined& scene, const CameraView& view, std::span<const TexturedMesh> meshes,
                   const RenderOptions& options, cv::Mat& color) {
  const Mesh& mesh = scene.mesh;
  color.create(g.triangle.size(), CV_8UC3);
  color.setTo(options.background);
  std::vector<TextureView> textures;
  for (const TexturedMesh& m : meshes)
    textures.push_back({m.texture->data, m.texture->step, m.texture->cols, m.texture->rows});
  cv::parallel_for_(cv::Range(0, g.triangle.rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      const int* tri = g.triangle.ptr<int>(y);
      const cv::Vec3f* bary = g.bary.ptr<cv::Vec3f>(y);
      auto* out = color.ptr<cv::Vec3b>(y);
      for (int x = 0; x < g.triangle.cols; ++x) {
        if (tri[x] < 0) continue;
        const int ia = mesh.triangles(0, tri[x]), ib = mesh.triangles(1, tri[x]), ic = mesh.triangles(2, tri[x]);
        const cv::Vec3f& w = bary[x];
        const float u = w[0] * mesh.uvs(0, ia) + w[1] * mesh.uvs(0, ib) + w[2] * mesh.uvs(0, ic);
        const float v = w[0] * mesh.uvs(1, ia) + w[1] * mesh.uvs(1, ib) + w[2] * mesh.uvs(1, ic);
        const TextureView& texture = textures[static_cast<std::size_t>(scene.owner[static_cast<std::size_t>(tri[x])])];
        const float light = w[0] * view.light[static_cast<std::size_t>(ia)] + w[1] * view.light[static_cast<std::size_t>(ib)] +
                            w[2] * view.light[static_cast<std::size_t>(ic)];
        alignas(16) int rgb[4];
        cv::v_store_aligned(rgb, cv::v_round(sample_bilinear(texture, u, v) * cv::v_setall_f32(light)));
        out[x] = cv::Vec3b(cv::saturate_cast<uchar>(rgb[0]), cv::saturate_cast<uchar>(rgb[1]), cv::saturate_cast<uchar>(rgb[2]));
      }
    }
  });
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
                      const RenderOptions& options, RenderSummary* summary, RenderBuffers* buffers) {
  const auto start = std::chrono::steady_clock::now();
  for (const TexturedMesh& m : meshes) {
    if (!m.mesh || !m.texture) throw Error(ErrorKind::internal, "render", "a scene mesh without its mesh or texture");
    check_render_inputs(*m.mesh, *m.texture, camera, options);
  }
  const Combined scene = combine(meshes);
  const int k = options.supersample;
  const CameraView view = view_of(scene.mesh, supersampled(camera, k), camera_from_mesh, options);
  RenderBuffers own;
  RenderBuffers& b = buffers ? *buffers : own;
  rasterize_gbuffer_into(view.screen, scene.mesh.triangles, camera.width() * k, camera.height() * k, b.gbuffer);
  const GBuffer& g = b.gbuffer;
  shade_preview(g, scene, view, meshes, options, b.shaded);
  cv::Mat out;
  if (k > 1) cv::resize(b.shaded, out, cv::Size(camera.width(), camera.height()), 0, 0, cv::INTER_AREA);
  else out = buffers ? b.shaded.clone() : b.shaded;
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
