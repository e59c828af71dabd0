// Ground truth agrees with the pictures: markers painted on the skin at the true landmarks are
// found in the rendered photo within 0.5 px of where the true rig projects the true landmarks.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/Dense>
#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "facecap/sim/raster.h"
#include "facecap/sim/virtual_rig.h"

namespace facecap::sim {
namespace {

TEST(SimLandmarks, MarkersDrawnAtTrueLandmarksAreFoundWhereTheRigProjectsThem) {
  SimOptions o;
  o.set_noise(false);
  // Light from everywhere: a shading gradient across a marker would pull its intensity centroid
  // towards the light, which is a property of the measurement, not of the ground truth.
  o.photo.ambient = 1.0;
  VirtualRig vr(o);
  const Subject& subject = vr.subject();
  // An expression with jaw rotation and lip moves, and a swayed head: the landmarks must follow
  // the deformation and the pose, not just sit on the rest mesh.
  const FaceState face = subject.face("viseme_aa");
  const Rigid3d pose = vr.head_pose(3, false);
  const RigDevice& photo = vr.rig().require("photo");
  const Rigid3d photo_from_rig = photo.rig_from_device.inverse();

  // Where each texel lies on the rest mesh: the mesh rasterised in texture space.
  // The marker texture is finer than the face's (4096 vs 1024 texels): a marker must be many
  // texels across, or its texel staircase moves its centroid by a good part of a pixel.
  const int tex = 4096;
  const TriMesh& mesh = subject.rest_mesh();
  std::vector<Eigen::Vector3f> in_texture(mesh.positions.size());
  for (std::size_t v = 0; v < in_texture.size(); ++v)
    in_texture[v] = Eigen::Vector3f(mesh.uvs[v].x() * tex - 0.5f, mesh.uvs[v].y() * tex - 0.5f, 1.f);
  const GBuffer uv_raster = rasterize(in_texture, mesh.triangles, {1, 1, 0, 0, tex, tex});
  const cv::Mat texel_position = interpolate(uv_raster, mesh.triangles, mesh.positions);
  const cv::Mat texel_triangle = uv_raster.triangle;
  auto rest_point = [&](const SurfacePoint& sp) {
    const Eigen::Vector3i& t = mesh.triangles[sp.triangle];
    return Eigen::Vector3f(sp.bary[0] * mesh.positions[t[0]] + sp.bary[1] * mesh.positions[t[1]] +
                           sp.bary[2] * mesh.positions[t[2]]);
  };
  std::vector<double> firm, all;  // brows and nose (iBUG 17-35); the rest
  for (int group = 0; group < 3; ++group) {  // every third landmark at a time, so markers stay apart
    FaceState marked = face;
    marked.albedo = cv::Mat(tex, tex, CV_32FC3, cv::Scalar::all(0.0));
    std::vector<int> ids;
    for (int i = group; i < 68; i += 3) {
      // A disc 1.2 mm across on the skin: every texel whose rest position lies within 0.6 mm
      // of the landmark's, whatever the texture's own scale and seams do there.
      const Eigen::Vector3f centre = rest_point(subject.landmarks()[i]);
      const Eigen::Vector2f uv = subject.uv(subject.landmarks()[i]);
      const int cx = static_cast<int>(uv.x() * tex), cy = static_cast<int>(uv.y() * tex);
      for (int y = std::max(0, cy - 60); y < std::min(tex, cy + 60); ++y)
        for (int x = std::max(0, cx - 60); x < std::min(tex, cx + 60); ++x) {
          const cv::Vec3f p = texel_position.at<cv::Vec3f>(y, x);
          if (texel_triangle.at<int>(y, x) < 0) continue;
          const float d = (Eigen::Vector3f(p[0], p[1], p[2]) - centre).norm();
          if (d < 0.0006f) marked.albedo.at<cv::Vec3f>(y, x) = cv::Vec3f::all(0.9f);
        }
      ids.push_back(i);
    }
    const cv::Mat image = vr.photo(subject.surface(marked, pose), 1);
    cv::Mat grey;
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
    grey.convertTo(grey, CV_64F);
    std::vector<std::pair<int, double>> found;  // landmark, error
    for (int i : ids) {
      const Eigen::Vector3d p = pose * subject.point(face, subject.landmarks()[i]);
      const auto px = photo.model.project(photo_from_rig * p);
      ASSERT_TRUE(px.has_value());
      // Intensity-weighted centroid above the background within a window around the prediction.
      const int r = 6;
      const int x0 = static_cast<int>(std::lround(px->x())), y0 = static_cast<int>(std::lround(px->y()));
      if (x0 - r < 0 || y0 - r < 0 || x0 + r >= grey.cols || y0 + r >= grey.rows) continue;
      double m = 0, mx = 0, my = 0;
      for (int y = y0 - r; y <= y0 + r; ++y)
        for (int x = x0 - r; x <= x0 + r; ++x) {
          const double w = std::max(0.0, grey.at<double>(y, x) - 15.0);
          m += w, mx += w * x, my += w * y;
        }
      if (m <= 0) continue;
      found.emplace_back(i, std::hypot(mx / m - px->x(), my / m - px->y()));
    }
    for (const auto& [id, err] : found) (id >= 17 && id <= 35 ? firm : all).push_back(err);
  }
  ASSERT_EQ(firm.size(), 19u);
  all.insert(all.end(), firm.begin(), firm.end());
  ASSERT_GE(all.size(), 60u);
  std::sort(firm.begin(), firm.end());
  std::sort(all.begin(), all.end());
  std::printf("landmark markers: brows+nose max %.3f px; all %zu: median %.3f px, 90%% %.3f px, max %.3f px\n",
              firm.back(), all.size(), all[all.size() / 2], all[all.size() * 9 / 10], all.back());
  // Tolerance of issue 3: 0.5 px. On the brows and the nose the skin is smooth and seen face on,
  // so a marker is a clean disc and its centroid is its centre's projection: every one must be
  // within 0.5 px. Jaw-line points sit on the silhouette (the disc is cut) and lid and lip points
  // on folds (the disc is bent), which biases the centroid itself; for all 68 the median must
  // still be well within 0.5 px.
  EXPECT_LT(firm.back(), 0.5);
  EXPECT_LT(all[all.size() / 2], 0.2);
}

}  // namespace
}  // namespace facecap::sim
