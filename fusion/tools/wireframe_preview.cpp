#include "wireframe_preview.h"

#include <opencv2/imgproc.hpp>

#include "facecap/blend/render/rasterizer.h"
#include "facecap/core/image_io.h"

namespace facecap::fusion::tools {
namespace {

constexpr int kShift = 4;  // sub-pixel bits for OpenCV's drawing

cv::Point texel(const blend::Mesh& mesh, int v, int size) {
  const float scale = static_cast<float>(size) * (1 << kShift);
  const float half = 0.5f * (1 << kShift);
  return {cvRound(mesh.uvs(0, v) * scale - half), cvRound(mesh.uvs(1, v) * scale - half)};
}

cv::Scalar region_colour(FaceRegion region) {
  static const cv::Scalar colours[kFaceRegionCount] = {
      {180, 200, 120}, {60, 90, 160},  {60, 90, 200},  {200, 120, 60}, {230, 150, 80}, {90, 170, 230},
      {140, 110, 200}, {170, 140, 230}, {70, 70, 210}, {160, 200, 200}, {120, 160, 140}};
  return colours[static_cast<int>(region)];
}

cv::Mat uv_layout(const StandardWireframe& w, int size) {
  cv::Mat image(size, size, CV_8UC3, cv::Scalar(30, 30, 30));
  const blend::Mesh& m = w.mesh;
  for (int t = 0; t < m.triangle_count(); ++t) {
    const cv::Point corners[3] = {texel(m, m.triangles(0, t), size), texel(m, m.triangles(1, t), size),
                                  texel(m, m.triangles(2, t), size)};
    cv::fillConvexPoly(image, corners, 3, region_colour(w.vertex_regions[static_cast<std::size_t>(m.triangles(0, t))]),
                       cv::LINE_AA, kShift);
  }
  for (int t = 0; t < m.triangle_count(); ++t) {
    for (int k = 0; k < 3; ++k) {
      cv::line(image, texel(m, m.triangles(k, t), size), texel(m, m.triangles((k + 1) % 3, t), size),
               cv::Scalar(70, 70, 70), 1, cv::LINE_AA, kShift);
    }
  }
  for (const auto& [name, loop] : w.boundary_loops) {
    for (std::size_t i = 0; i < loop.size(); ++i)
      cv::line(image, texel(m, loop[i], size), texel(m, loop[(i + 1) % loop.size()], size), cv::Scalar(255, 255, 255), 2,
               cv::LINE_AA, kShift);
  }
  for (int v : w.ibug68) cv::circle(image, texel(m, v, size), 4 << kShift, cv::Scalar(0, 0, 255), cv::FILLED, cv::LINE_AA, kShift);
  return image;
}

}  // namespace

void write_wireframe_previews(const StandardWireframe& wireframe, const std::filesystem::path& dir) {
  const cv::Mat layout = uv_layout(wireframe, 1024);
  write_image(dir / "uv_layout.png", layout);
  Rigid3d camera_from_mesh;
  const CameraModel camera = blend::render::framing_camera(wireframe.mesh, 800, 800, &camera_from_mesh);
  write_image(dir / "front.png", blend::render::render_mesh(wireframe.mesh, layout, camera, camera_from_mesh));
  // Turned towards the subject's right and seen a little from below, so the open lids and lips
  // show: a turn about the mesh's centre, then the framing camera.
  const Eigen::Vector3d centre =
      0.5 * (wireframe.mesh.positions.rowwise().minCoeff() + wireframe.mesh.positions.rowwise().maxCoeff()).cast<double>();
  const Eigen::Quaterniond turn = Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX());
  const Rigid3d about_centre(turn, centre - turn * centre);
  write_image(dir / "turned.png", blend::render::render_mesh(wireframe.mesh, layout, camera, camera_from_mesh * about_centre));
}

}  // namespace facecap::fusion::tools
