// The preview rasteriser: perspective-correct texturing against the analytic projection of a
// tilted textured plane, the z-buffer against draw order, and the silhouette of the virtual rig's
// ground-truth head (its neutral) against its projected vertices.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "facecap/blend/render/rasterizer.h"
#include "truth_model_cache.h"

namespace facecap::blend::render {
namespace {

// A unit-less square of side `size` centred at `centre`, turned by `yaw` about the y axis,
// uv (0,0) top-left to (1,1) bottom-right.
Mesh quad(const Eigen::Vector3f& centre, float size, float yaw) {
  Mesh m;
  m.positions.resize(3, 4);
  m.uvs.resize(2, 4);
  const Eigen::Matrix3f r = Eigen::AngleAxisf(yaw, Eigen::Vector3f::UnitY()).toRotationMatrix();
  const float h = size / 2;
  const Eigen::Vector3f corners[4] = {{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}};
  const Eigen::Vector2f uvs[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (int i = 0; i < 4; ++i) {
    m.positions.col(i) = centre + r * corners[i];
    m.uvs.col(i) = uvs[i];
  }
  m.triangles.resize(3, 2);
  m.triangles.col(0) << 0, 1, 2;
  m.triangles.col(1) << 0, 2, 3;
  return m;
}

// Two quads as one mesh, `first`'s triangles first.
Mesh side_by_side(const Mesh& first, const Mesh& second) {
  Mesh both;
  both.positions.resize(3, 8);
  both.positions << first.positions, second.positions;
  both.uvs.resize(2, 8);
  both.uvs << first.uvs, second.uvs;
  both.triangles.resize(3, 4);
  both.triangles << first.triangles, (second.triangles.array() + 4).matrix();
  return both;
}

const CameraModel kCamera(640, 480, {600, 600, 319.5, 239.5, 0, 0, 0, 0, 0});

RenderOptions flat() {
  RenderOptions o;
  o.shading = false;
  o.supersample = 1;
  o.background = cv::Scalar(0, 0, 0);
  return o;
}

TEST(Rasterizer, TexturingIsPerspectiveCorrect) {
  // Left half of the texture red, right half blue: the boundary is the plane's u = 0.5 line.
  cv::Mat texture(64, 64, CV_8UC3, cv::Scalar(0, 0, 255));
  texture(cv::Rect(32, 0, 32, 64)).setTo(cv::Scalar(255, 0, 0));
  const float yaw = 1.0f;  // 57 degrees: strong foreshortening
  const Mesh m = quad({0, 0, 1.0f}, 0.6f, yaw);
  const cv::Mat image = render_mesh(m, texture, kCamera, Rigid3d::identity(), flat());
  // Along the middle row, the first blue pixel.
  const int row = 240;
  int boundary = -1;
  for (int x = 0; x < image.cols; ++x) {
    const cv::Vec3b px = image.at<cv::Vec3b>(row, x);
    if (px[0] > 128 && px[2] < 128) {
      boundary = x;
      break;
    }
  }
  ASSERT_GE(boundary, 0);
  // The u = 0.5 line is the plane's centre line, which projects to the principal point's column;
  // affine (screen-linear) interpolation would put it at the mid-point of the projected edges.
  const double expected = 319.5;
  auto project_x = [&](float x_local) {
    const Eigen::Vector3f p = Eigen::Vector3f(0, 0, 1.0f) + Eigen::AngleAxisf(yaw, Eigen::Vector3f::UnitY()) * Eigen::Vector3f(x_local, 0, 0);
    return 600.0 * p.x() / p.z() + 319.5;
  };
  const double affine = 0.5 * (project_x(-0.3f) + project_x(0.3f));
  EXPECT_NEAR(boundary, expected, 1.0);
  ASSERT_GT(std::abs(affine - expected), 10.0);  // so the check tells the two apart
}

TEST(Rasterizer, NearerSurfaceWinsWhateverTheDrawOrder) {
  const cv::Mat texture(8, 8, CV_8UC3, cv::Scalar(200, 200, 200));
  for (bool near_first : {true, false}) {
    Mesh a = quad({0, 0, 1.0f}, 0.4f, 0), b = quad({0.05f, 0, 1.5f}, 0.8f, 0);
    // Near quad's texture coordinates at u < 0.5 and the far one's at u > 0.5 of a two-colour texture.
    cv::Mat two(8, 16, CV_8UC3, cv::Scalar(0, 255, 0));
    two(cv::Rect(8, 0, 8, 8)).setTo(cv::Scalar(0, 0, 255));
    a.uvs.row(0) *= 0.4f;
    b.uvs.row(0) = (b.uvs.row(0).array() * 0.4f + 0.6f).matrix();
    const Mesh both = near_first ? side_by_side(a, b) : side_by_side(b, a);
    const cv::Mat image = render_mesh(both, two, kCamera, Rigid3d::identity(), flat());
    const cv::Vec3b centre = image.at<cv::Vec3b>(240, 320);
    EXPECT_GT(centre[1], 200) << "near quad (green) hidden, near_first=" << near_first;
    EXPECT_LT(centre[2], 50);
    // Outside the near quad but inside the far one: red.
    EXPECT_GT(image.at<cv::Vec3b>(240, 470)[2], 200);
  }
}

// A face with a hole (two quads side by side, a gap between them) and a part behind it: the part
// shows through the hole and nowhere else; moved in front, it hides the face. Each keeps its own
// texture.
TEST(Rasterizer, PartsAreDepthTestedWithTheFace) {
  const Mesh face = side_by_side(quad({-0.15f, 0, 1.0f}, 0.2f, 0), quad({0.15f, 0, 1.0f}, 0.2f, 0));
  const cv::Mat skin(8, 8, CV_8UC3, cv::Scalar(120, 150, 200));
  const cv::Mat dark(8, 8, CV_8UC3, cv::Scalar(10, 10, 60));
  for (const float z : {1.3f, 0.8f}) {
    const Mesh part = quad({0, 0, z}, 0.5f, 0);
    const std::vector<TexturedMesh> scene{{&face, &skin}, {&part, &dark}};
    const cv::Mat image = render_meshes(scene, kCamera, Rigid3d::identity(), flat());
    const cv::Vec3b hole = image.at<cv::Vec3b>(240, 320), on_face = image.at<cv::Vec3b>(240, 320 + 90);
    EXPECT_EQ(hole, cv::Vec3b(10, 10, 60)) << "z " << z;
    EXPECT_EQ(on_face, z > 1 ? cv::Vec3b(120, 150, 200) : cv::Vec3b(10, 10, 60)) << "z " << z;
  }
}

// Triangles whose outward normal (the mean of its vertices' normals) points towards the camera.
int camera_facing_triangles(const Mesh& mesh, const Rigid3d& camera_from_mesh) {
  const Eigen::Matrix3d rotation = camera_from_mesh.rotation.toRotationMatrix();
  int facing = 0;
  for (int t = 0; t < mesh.triangle_count(); ++t) {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      centre += camera_from_mesh * mesh.positions.col(mesh.triangles(k, t)).cast<double>() / 3.0;
      normal += rotation * mesh.normals.col(mesh.triangles(k, t)).cast<double>();
    }
    if (normal.dot(centre) < 0) ++facing;
  }
  return facing;
}

TEST(Rasterizer, HeadSilhouetteMatchesItsProjectedVertices) {
  const Model& model = test::cached_truth_model(test::kSmallTextureSize);
  const Mesh head = model.neutral_mesh();
  const cv::Mat& albedo = model.neutral.texture;
  // 800 px: most of the subject's coarse triangles (~1.5 mm edges) are then a few pixels across, so
  // a triangle the z-buffer lets through is mostly seen in a pixel (at 400 px many of the face's fall
  // between pixel centres).
  constexpr int kSide = 800;
  Rigid3d pose;
  const CameraModel camera = framing_camera(head, kSide, kSide, &pose);
  RenderOptions o = flat();
  o.background = cv::Scalar(255, 0, 255);
  RenderSummary summary;
  const cv::Mat image = render_mesh(head, albedo, camera, pose, o, &summary);
  cv::Mat covered;
  cv::inRange(image, cv::Scalar(255, 0, 255), cv::Scalar(255, 0, 255), covered);
  cv::bitwise_not(covered, covered);
  const cv::Rect drawn = cv::boundingRect(covered);
  // Bounding box of the projected vertices.
  float x0 = 1e9f, x1 = -1e9f, y0 = 1e9f, y1 = -1e9f;
  for (int v = 0; v < head.vertex_count(); ++v) {
    const auto px = camera.project(pose * head.positions.col(v).cast<double>());
    ASSERT_TRUE(px.has_value());
    x0 = std::min(x0, static_cast<float>(px->x()));
    x1 = std::max(x1, static_cast<float>(px->x()));
    y0 = std::min(y0, static_cast<float>(px->y()));
    y1 = std::max(y1, static_cast<float>(px->y()));
  }
  EXPECT_NEAR(drawn.x, x0, 1.5);
  EXPECT_NEAR(drawn.x + drawn.width - 1, x1, 1.5);
  EXPECT_NEAR(drawn.y, y0, 1.5);
  EXPECT_NEAR(drawn.y + drawn.height - 1, y1, 1.5);
  // The head fills the view as framing_camera promises (about 90% of the side).
  EXPECT_GT(std::max(drawn.height, drawn.width), 0.85 * kSide);
  // Most triangles that face the camera are seen. About a third of them are hidden behind others
  // whatever the size (the ears, the folds of the nostrils, lips and lids: 66 % are seen at 1600 px),
  // and at this size some of the face's smallest fall between pixel centres (55 % are seen): half of
  // them is the bound, which a rasteriser that dropped or misplaced triangles would not reach.
  EXPECT_GT(summary.triangles_drawn, camera_facing_triangles(head, pose) / 2);
  // The face's centre is skin from the albedo, not background.
  const cv::Vec3b centre = image.at<cv::Vec3b>(kSide / 2, kSide / 2);
  EXPECT_FALSE(centre == cv::Vec3b(255, 0, 255));
}

TEST(Rasterizer, TurntableTurnsAboutTheVerticalAxis) {
  const Mesh head = test::cached_truth_model(test::kSmallTextureSize).neutral_mesh();
  Rigid3d pose;
  framing_camera(head, 100, 100, &pose);
  const Rigid3d turned = turntable_pose(head, pose, M_PI / 2);
  // A quarter turn maps the mesh centre to itself and x onto -z (rotation about y).
  const Eigen::Vector3d c = 0.5 * (head.positions.rowwise().minCoeff() + head.positions.rowwise().maxCoeff()).cast<double>();
  EXPECT_LT(((turned * c) - (pose * c)).norm(), 1e-9);
  const Eigen::Vector3d dx = turned * (c + Eigen::Vector3d::UnitX()) - turned * c;
  EXPECT_LT((dx - Eigen::Vector3d(0, 0, -1)).norm(), 1e-9);
}

}  // namespace
}  // namespace facecap::blend::render
