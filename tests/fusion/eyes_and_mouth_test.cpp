// The eyeballs and the mouth interior (fusion/eyes_and_mouth.h) on the standard wireframe itself,
// placed in front of a camera like the virtual rig's photo camera (a face 0.7 m away, half the
// rig's resolution). The photo is drawn by blend's preview renderer with eyeballs of a known eye
// texture; the generator must place its globes behind the lid openings and recover that texture.
// An open-mouth target is made by turning the lower face about a jaw axis. With
// FACECAP_TEST_IMAGES=DIR, the pictures (photo, open mouth, a side view, the parts alone) and the
// model with its parts are kept in DIR to look at.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <opencv2/imgproc.hpp>

#include "facecap/blend/model.h"
#include "facecap/blend/render/rasterizer.h"
#include "facecap/core/image_io.h"
#include "facecap/fusion/eyes_and_mouth.h"
#include "test_support.h"

namespace facecap::fusion {
namespace {

constexpr double kDeg = std::numbers::pi / 180;
// The virtual rig's photo camera (sim/rig_model.cpp) at half its size: 640x512, its lens distortion.
const CameraModel kCamera(640, 512, {1200, 1200.96, 322.5, 251.5, -0.09, 0.14, 0.0004, -0.0003, 0});
// The nose tip (z = -0.076 in the wireframe's frame) 0.7 m along the camera's axis, as the rig stages the subject.
const Rigid3d kCameraFromMesh(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, -0.01, 0.776));
// BGR: a blue iris, a black pupil, the white of the eye, and skin.
const cv::Vec3b kIris(170, 95, 40), kPupil(20, 20, 20), kSclera(225, 230, 235), kSkin(120, 150, 200);
const cv::Scalar kBackground(0, 255, 0);
constexpr double kJawTurnDeg = 14;
// The jaw's hinge in the wireframe's frame: level with the nose's base, 3 cm behind the origin.
const Eigen::Vector3f kHinge(0, 0.005f, 0.03f);

// The known eye texture in the generator's layout (eyeball.h): pupil and iris by the angle from the axis.
cv::Mat known_eye_texture(const EyeballOptions& o) {
  const int n = o.texture_size;
  cv::Mat out(n, n, CV_8UC3);
  const double r = o.diameter_m / 2;
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const double rho = std::hypot((x + 0.5) / n * 2 - 1, (y + 0.5) / n * 2 - 1);
      const double theta = rho / kSphereRho * kSphereThetaDeg * kDeg;
      const double across = r * std::sin(std::min(theta, 90 * kDeg));
      out.at<cv::Vec3b>(y, x) = theta < 90 * kDeg && across < o.pupil_diameter_m / 2 ? kPupil
                                : theta < 90 * kDeg && across < o.iris_diameter_m / 2 ? kIris
                                                                                      : kSclera;
    }
  }
  return out;
}

blend::render::RenderOptions flat() {
  blend::render::RenderOptions o;
  o.shading = false;
  o.supersample = 1;
  o.background = kBackground;
  return o;
}

// The lower face turned down about an axis through the jaw joints (in front of the ears, level
// with the nose's base), fully below the mouth line and fading out above it and towards the ears.
Eigen::Matrix3Xf open_mouth(const StandardWireframe& w) {
  const Eigen::Matrix3Xf& p = w.mesh.positions;
  const float mouth_y = p.col(w.ibug68[62]).y() / 2 + p.col(w.ibug68[66]).y() / 2;
  const Eigen::Matrix3f turn = Eigen::AngleAxisf(static_cast<float>(kJawTurnDeg * kDeg), Eigen::Vector3f::UnitX()).toRotationMatrix();
  Eigen::Matrix3Xf out = p;
  for (int i = 0; i < p.cols(); ++i) {
    const float below = std::clamp((p(1, i) - mouth_y + 0.001f) / 0.004f, 0.0f, 1.0f);
    const float inside = std::clamp((0.075f - std::abs(p(0, i))) / 0.02f, 0.0f, 1.0f);
    const Eigen::Vector3f turned = turn * (p.col(i) - kHinge) + kHinge;
    out.col(i) = p.col(i) + below * inside * (turned - p.col(i));
  }
  return out;
}

struct Scene {
  StandardWireframe wireframe = load_standard_wireframe();
  EyesAndMouthOptions options;
  cv::Mat skin = cv::Mat(8, 8, CV_8UC3, cv::Scalar(kSkin[0], kSkin[1], kSkin[2]));
  cv::Mat known_eye;
  cv::Mat photo;  // the neutral with eyeballs of the known texture
  std::vector<Eigen::Matrix3Xf> targets;
  std::vector<blend::Part> parts;
  EyesAndMouthSummary summary;
};

const Scene& scene() {
  static const Scene s = [] {
    Scene out;
    out.known_eye = known_eye_texture(out.options.eyes);
    const blend::Mesh left = eyeball_mesh(place_eyeball(out.wireframe, out.wireframe.mesh.positions, "eye_left"));
    const blend::Mesh right = eyeball_mesh(place_eyeball(out.wireframe, out.wireframe.mesh.positions, "eye_right"));
    const std::vector<blend::render::TexturedMesh> meshes{{&out.wireframe.mesh, &out.skin}, {&left, &out.known_eye}, {&right, &out.known_eye}};
    out.photo = blend::render::render_meshes(meshes, kCamera, kCameraFromMesh, flat());
    if (const char* dir = std::getenv("FACECAP_TEST_IMAGES")) write_image(std::string(dir) + "/photo.png", out.photo);
    out.targets.push_back(open_mouth(out.wireframe));
    out.parts = make_eyes_and_mouth(out.wireframe, out.wireframe.mesh.positions, out.targets, out.photo, kCamera, kCameraFromMesh,
                                    out.options, &out.summary);
    return out;
  }();
  return s;
}

double colour_distance(const cv::Vec3f& a, const cv::Vec3b& b) { return cv::norm(a - cv::Vec3f(b[0], b[1], b[2]), cv::NORM_INF); }

// Anatomy: the globe's front pole level with the lid opening puts its centre one radius (12 mm)
// behind the opening; lids that bulge in front of it push it back by at most ~2.5 mm more
// (measured: 12.0 mm for both eyes of the wireframe; no margin vertex needed more room).
TEST(EyesAndMouth, EyeballsSitBehindTheLidOpenings) {
  const Scene& s = scene();
  for (const std::string loop : {"eye_left", "eye_right"}) {
    SCOPED_TRACE(loop);
    const EyeballPlacement p = place_eyeball(s.wireframe, s.wireframe.mesh.positions, loop);
    EXPECT_NEAR(p.radius, 0.012, 1e-12);
    EXPECT_GE(p.depth_behind_opening(), p.radius - 1e-9);
    EXPECT_LE(p.depth_behind_opening(), p.radius + 0.0025);
    // Out of the face, towards the camera in front of it (the camera looks along +z).
    EXPECT_LT(p.axis.z(), -0.9);
    EXPECT_GT(p.centre.x() * (loop == "eye_left" ? 1 : -1), 0.02);  // the subject's left is +x
    // No lid-margin vertex inside the globe (0.5 mm clearance, less a rounding allowance).
    for (int v : s.wireframe.boundary_loops.at(loop))
      EXPECT_GE((s.wireframe.mesh.positions.col(v).cast<double>() - p.centre).norm(), p.radius + 0.0005 - 1e-7);
    // The centre is seen through the opening: it projects inside the projected lid margin.
    std::vector<cv::Point2f> opening;
    for (int v : s.wireframe.boundary_loops.at(loop)) {
      const auto px = kCamera.project(kCameraFromMesh * s.wireframe.mesh.positions.col(v).cast<double>());
      ASSERT_TRUE(px.has_value());
      opening.emplace_back(static_cast<float>(px->x()), static_cast<float>(px->y()));
    }
    const auto centre = kCamera.project(kCameraFromMesh * p.centre);
    ASSERT_TRUE(centre.has_value());
    EXPECT_GT(cv::pointPolygonTest(opening, cv::Point2f(static_cast<float>(centre->x()), static_cast<float>(centre->y())), true), 1.5);
  }
  EXPECT_EQ(s.summary.eye_left.centre, place_eyeball(s.wireframe, s.wireframe.mesh.positions, "eye_left").centre);
}

// The iris is 20 px across in this photo: its median is the known colour within 10 levels (the
// lid-margin allowance keeps skin out; bilinear sampling at the iris's edges is outvoted; measured:
// exact). docs/accuracy.md, "Eyes and mouth interior".
TEST(EyesAndMouth, EyeTextureRecoversTheIrisAndFillsWhatTheLidsHide) {
  const Scene& s = scene();
  const EyeballOptions& o = s.options.eyes;
  for (const std::string loop : {"eye_left", "eye_right"}) {
    SCOPED_TRACE(loop);
    const EyeballPlacement p = place_eyeball(s.wireframe, s.wireframe.mesh.positions, loop);
    const EyeTexture t = sample_eye_texture(s.wireframe, s.wireframe.mesh.positions, loop, p, s.photo, kCamera, kCameraFromMesh, o);
    EXPECT_LT(colour_distance(t.iris, kIris), 10.0);
    EXPECT_LT(colour_distance(t.sclera, kSclera), 10.0);
    // The lids hide most of the front (the wireframe's eyes are narrow): 9.1% is seen.
    EXPECT_GT(t.seen_fraction, 0.05);
    EXPECT_LT(t.seen_fraction, 0.9);
    // Seen and filled alike: the texture matches the known one at 95% of the front's texels
    // within 30 levels (measured 97.3%; the rest lie at the iris's and pupil's edges, where one
    // photo pixel spans ~6 texels and the unsupersampled photo's edges are aliased).
    long front = 0, close = 0;
    for (int y = 0; y < o.texture_size; ++y) {
      for (int x = 0; x < o.texture_size; ++x) {
        const double rho = std::hypot((x + 0.5) / o.texture_size * 2 - 1, (y + 0.5) / o.texture_size * 2 - 1);
        if (rho / kSphereRho * kSphereThetaDeg >= 90) continue;
        ++front;
        const cv::Vec3b a = t.texture.at<cv::Vec3b>(y, x);
        close += colour_distance(cv::Vec3f(a[0], a[1], a[2]), s.known_eye.at<cv::Vec3b>(y, x)) <= 30;
      }
    }
    EXPECT_GT(static_cast<double>(close) / static_cast<double>(front), 0.95);
  }
}

TEST(EyesAndMouth, PartsHaveOnePlacementPerTargetAndAreDeterministic) {
  const Scene& s = scene();
  ASSERT_EQ(s.parts.size(), 3u);
  EXPECT_EQ(s.parts[0].name, "eye_left");
  EXPECT_EQ(s.parts[1].name, "eye_right");
  EXPECT_EQ(s.parts[2].name, "mouth");
  for (const blend::Part& part : s.parts) EXPECT_EQ(blend::validate_part(part, s.targets.size()), "") << part.name;
  // The head did not move: the eyeballs stay where they are.
  EXPECT_LT((s.parts[0].target_positions[0] - s.parts[0].mesh.positions).cwiseAbs().maxCoeff(), 1e-6f);
  const auto again = make_eyes_and_mouth(s.wireframe, s.wireframe.mesh.positions, s.targets, s.photo, kCamera, kCameraFromMesh, s.options);
  for (std::size_t i = 0; i < again.size(); ++i) {
    EXPECT_EQ(again[i].mesh.positions, s.parts[i].mesh.positions);
    EXPECT_EQ(cv::norm(again[i].texture, s.parts[i].texture, cv::NORM_INF), 0.0);
  }
}

// The chin region is turned rigidly by the test's jaw: its fitted motion is that turn (to 0.05
// deg, float rounding), and the lower teeth and the tongue go with it while the upper teeth stay.
TEST(EyesAndMouth, LowerTeethFollowTheJaw) {
  const Scene& s = scene();
  EXPECT_NEAR(s.summary.widest_jaw_opening_deg, kJawTurnDeg, 0.05);
  const blend::Part& mouth = s.parts[2];
  const Eigen::Matrix3Xf moved = mouth.target_positions[0] - mouth.mesh.positions;
  const MouthLayout l = mouth_layout(s.wireframe);
  ASSERT_EQ(l.end, mouth.mesh.vertex_count());
  EXPECT_LT(moved.middleCols(l.upper_teeth, l.lower_teeth - l.upper_teeth).cwiseAbs().maxCoeff(), 1e-6f);
  // The lower teeth and the tongue turn with the jaw: each vertex exactly as the test's turn moves it.
  const Eigen::Matrix3f turn = Eigen::AngleAxisf(static_cast<float>(kJawTurnDeg * kDeg), Eigen::Vector3f::UnitX()).toRotationMatrix();
  for (int v = l.lower_teeth; v < l.end; ++v) {
    const Eigen::Vector3f expected = turn * (mouth.mesh.positions.col(v) - kHinge) + kHinge;
    EXPECT_LT((mouth.target_positions[0].col(v) - expected).norm(), 2e-5f) << v;  // float rounding of the fit
  }
  EXPECT_GT(moved.middleCols(l.lower_teeth, l.end - l.lower_teeth).colwise().norm().minCoeff(), 0.005f);  // > 5 mm
}

// The open mouth rendered with its parts: inside the lip margin no background shows; the
// cavity's dark red and black, the teeth's white and the tongue do.
TEST(EyesAndMouth, AnOpenMouthShowsTeethAndADarkCavity) {
  const Scene& s = scene();
  blend::Mesh face = s.wireframe.mesh;
  face.positions = s.targets[0];
  blend::Mesh mouth = s.parts[2].mesh;
  mouth.positions = s.parts[2].target_positions[0];
  blend::Mesh left = s.parts[0].mesh, right = s.parts[1].mesh;
  const std::vector<blend::render::TexturedMesh> meshes{
      {&face, &s.skin}, {&left, &s.parts[0].texture}, {&right, &s.parts[1].texture}, {&mouth, &s.parts[2].texture}};
  const cv::Mat image = blend::render::render_meshes(meshes, kCamera, kCameraFromMesh, flat());
  if (const char* dir = std::getenv("FACECAP_TEST_IMAGES")) {
    write_image(std::string(dir) + "/open_mouth.png", image);
    const Eigen::Quaterniond spin(Eigen::AngleAxisd(70 * kDeg, Eigen::Vector3d::UnitY()));
    const std::vector<blend::render::TexturedMesh> parts_only{meshes.begin() + 1, meshes.end()};
    write_image(std::string(dir) + "/side.png", blend::render::render_meshes(meshes, kCamera, Rigid3d(spin, kCameraFromMesh.translation), flat()));
    write_image(std::string(dir) + "/parts.png", blend::render::render_meshes(parts_only, kCamera, kCameraFromMesh, flat()));
  }
  std::vector<cv::Point> lips;
  for (int v : s.wireframe.boundary_loops.at("mouth")) {
    const auto px = kCamera.project(kCameraFromMesh * face.positions.col(v).cast<double>());
    ASSERT_TRUE(px.has_value());
    lips.emplace_back(static_cast<int>(std::lround(px->x())), static_cast<int>(std::lround(px->y())));
  }
  cv::Mat inside = cv::Mat::zeros(image.size(), CV_8U);
  cv::fillPoly(inside, std::vector<std::vector<cv::Point>>{lips}, cv::Scalar(255));
  cv::erode(inside, inside, cv::Mat(), cv::Point(-1, -1), 2);  // off the lips' edge pixels
  long pixels = 0, background = 0, dark = 0, teeth = 0;
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      if (!inside.at<uchar>(y, x)) continue;
      const cv::Vec3b c = image.at<cv::Vec3b>(y, x);
      ++pixels;
      background += c == cv::Vec3b(0, 255, 0);
      dark += c[0] + c[1] + c[2] < 3 * 70;
      teeth += std::min({c[0], c[1], c[2]}) > 110 && std::max({c[0], c[1], c[2]}) - std::min({c[0], c[1], c[2]}) < 60;
    }
  }
  // Measured: 1607 pixels inside, 62% dark, 16% teeth (the rest the tongue), no background.
  ASSERT_GT(pixels, 500);  // the mouth is open by ~15 mm: ~25 px tall, ~70 px wide
  EXPECT_EQ(background, 0);
  EXPECT_GT(static_cast<double>(dark) / pixels, 0.3);
  EXPECT_GT(static_cast<double>(teeth) / pixels, 0.05);
}

// The parts in a model directory: written and read back by blend's model format with the face
// (the wireframe's neutral and the open mouth as "mouth_open_wide"), and drawn by `facecap blend`
// in its rendered view: the open mouth shows no background.
TEST(EyesAndMouth, AModelWithPartsRoundTripsAndFacecapBlendDrawsThem) {
  const Scene& s = scene();
  blend::Model model;
  model.topology = s.wireframe.mesh;
  model.neutral = blend::make_face("neutral", s.wireframe.mesh.positions, cv::Mat(64, 64, CV_8UC3, cv::Scalar(kSkin[0], kSkin[1], kSkin[2])));
  model.targets.push_back(blend::make_face("mouth_open_wide", s.targets[0], model.neutral.texture.clone()));
  model.parts = s.parts;
  // The model's frame is the camera's (docs/formats.md): move the wireframe's meshes into it.
  const Eigen::Matrix3f r = kCameraFromMesh.rotation.toRotationMatrix().cast<float>();
  const Eigen::Vector3f t = kCameraFromMesh.translation.cast<float>();
  auto to_camera = [&](Eigen::Matrix3Xf& p) { p = (r * p).colwise() + t; };
  to_camera(model.neutral.positions);
  to_camera(model.targets[0].positions);
  for (blend::Part& part : model.parts) {
    to_camera(part.mesh.positions);
    for (Eigen::Matrix3Xf& p : part.target_positions) to_camera(p);
  }
  test::ScratchDir dir("eyes-and-mouth-model");
  const char* keep = std::getenv("FACECAP_TEST_IMAGES");
  const std::filesystem::path out = keep ? std::filesystem::path(keep) / "model" : dir.path();
  blend::write_model_dir(model, out);
  const blend::Model back = blend::read_model_dir(out);
  ASSERT_EQ(back.parts.size(), 3u);
  EXPECT_EQ(back.parts[2].mesh.triangles, s.parts[2].mesh.triangles);
  EXPECT_EQ(cv::norm(back.parts[0].texture, s.parts[0].texture, cv::NORM_INF), 0.0);

  const auto view = test::run_facecap({"blend", "--model", out.string(), "--weights", "mouth_open_wide=1", "--method", "rgb",
                                       "--unlit", "--size", "640", "--out", (out / "open.png").string()});
  ASSERT_EQ(view.exit_code, 0) << view.err;
  const cv::Mat image = read_image(out / "open.png");
  // Without a rig the view frames the neutral from the front: the mouth lies below the image's
  // centre. Down the middle column, the first run of pixels that are not skin is the open mouth
  // (the face's outline is further down): none of it is the background's grey.
  auto is_skin = [](const cv::Vec3b& c) { return colour_distance(cv::Vec3f(c[0], c[1], c[2]), kSkin) < 20; };
  int y = image.rows / 2;
  const int x = image.cols / 2;
  while (y < image.rows && is_skin(image.at<cv::Vec3b>(y, x))) ++y;
  int inside = 0, grey = 0;
  for (; y < image.rows && !is_skin(image.at<cv::Vec3b>(y, x)); ++y, ++inside)
    grey += colour_distance(cv::Vec3f(48, 48, 48), image.at<cv::Vec3b>(y, x)) < 4;
  EXPECT_GT(inside, 10);  // the open mouth, ~15 mm tall
  EXPECT_EQ(grey, 0);
}

TEST(EyesAndMouth, BadInputIsRefused) {
  const Scene& s = scene();
  const Eigen::Matrix3Xf short_mesh = s.wireframe.mesh.positions.leftCols(100);
  EXPECT_THROW(place_eyeball(s.wireframe, short_mesh, "eye_left"), Error);
  EXPECT_THROW(place_eyeball(s.wireframe, s.wireframe.mesh.positions, "mouth"), Error);
  EXPECT_THROW(make_eyes_and_mouth(s.wireframe, s.wireframe.mesh.positions, {short_mesh}, s.photo, kCamera, kCameraFromMesh), Error);
  EXPECT_THROW(make_eyes_and_mouth(s.wireframe, s.wireframe.mesh.positions, {}, cv::Mat(10, 10, CV_8UC3), kCamera, kCameraFromMesh), Error);
  EyesAndMouthOptions bad;
  bad.eyes.diameter_m = 0.1;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("diameter"), std::string::npos);
}

}  // namespace
}  // namespace facecap::fusion
