// Texture normalisation (fusion/texture_bake.h) against a known texture: the standard wireframe,
// textured with smooth random colours, is drawn by blend's preview renderer (albedo, no
// supersampling) through a lens with distortion, and the photo is baked back into the layout.
// The renderer and the baker share only the rasteriser; what the baker sees is checked by casting
// rays against the mesh's triangles here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "facecap/blend/render/rasterizer.h"
#include "facecap/fusion/texture_bake.h"
#include "test_support.h"

namespace facecap::fusion {
namespace {

constexpr int kSize = 1024;  // the default texture size
// 640x512, a face about 330 px wide, barrel distortion as a real lens has.
const CameraModel kCamera(640, 512, {1000, 1000, 321.3, 254.8, -0.12, 0.05, 0.0008, -0.0005, 0});

struct Pose {
  Eigen::Matrix3Xf positions;  // the wireframe in the camera's frame
  cv::Mat photo;
};

struct Scene {
  StandardWireframe wireframe = load_standard_wireframe();
  TextureBaker baker{wireframe};
  cv::Mat known;   // the face's true texture
  Pose frontal;    // looking at the face from the front
  Pose turned;     // turned by 50 degrees: the far cheek faces away or hides behind the nose
};

// Smooth random colours: uniform noise blurred to blobs of ~10 texels, stretched to 40..215 so
// that no gain or offset of the tests clips.
cv::Mat smooth_random_texture() {
  cv::Mat noise(kSize, kSize, CV_32FC3);
  cv::RNG rng(20261222);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 1);
  cv::GaussianBlur(noise, noise, cv::Size(0, 0), 10);
  std::vector<cv::Mat> channels;
  cv::split(noise, channels);
  for (cv::Mat& c : channels) cv::normalize(c, c, 40, 215, cv::NORM_MINMAX);
  cv::Mat out;
  cv::merge(channels, noise);
  noise.convertTo(out, CV_8UC3);
  return out;
}

Pose render(const StandardWireframe& w, const cv::Mat& texture, double yaw_rad) {
  const Eigen::Quaterniond spin(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitY()));
  const Rigid3d camera_from_mesh(spin, Eigen::Vector3d(0, 0.005, 0.45));
  blend::render::RenderOptions flat;
  flat.shading = false;
  flat.supersample = 1;
  flat.background = cv::Scalar(0, 0, 0);
  Pose pose;
  pose.photo = blend::render::render_mesh(w.mesh, texture, kCamera, camera_from_mesh, flat);
  const Eigen::Matrix3f r = camera_from_mesh.rotation.toRotationMatrix().cast<float>();
  pose.positions = (r * w.mesh.positions).colwise() + camera_from_mesh.translation.cast<float>();
  return pose;
}

const Scene& scene() {
  static const Scene s = [] {
    Scene out;
    out.known = smooth_random_texture();
    out.frontal = render(out.wireframe, out.known, 0.0);
    out.turned = render(out.wireframe, out.known, 50 * M_PI / 180);
    return out;
  }();
  return s;
}

// The frontal photo baked: the neutral of the tests that need one.
const BakedTexture& frontal_bake() {
  static const BakedTexture b = scene().baker.bake(scene().frontal.positions, scene().frontal.photo, kCamera);
  return b;
}

cv::Mat state_is(const BakedTexture& b, TexelState s) { return b.state == static_cast<int>(s); }

// Per-channel absolute differences of two textures on the texels of `mask`, sorted.
std::vector<int> differences(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask) {
  std::vector<int> out;
  for (int y = 0; y < a.rows; ++y)
    for (int x = 0; x < a.cols; ++x)
      if (mask.at<uchar>(y, x))
        for (int c = 0; c < 3; ++c) out.push_back(std::abs(a.at<cv::Vec3b>(y, x)[c] - b.at<cv::Vec3b>(y, x)[c]));
  std::sort(out.begin(), out.end());
  return out;
}

double mean_of(const std::vector<int>& v) {
  double sum = 0;
  for (int d : v) sum += d;
  return v.empty() ? 0 : sum / static_cast<double>(v.size());
}

int percentile(const std::vector<int>& sorted, double q) {
  return sorted.empty() ? 0 : sorted[static_cast<std::size_t>(q * static_cast<double>(sorted.size() - 1))];
}

TEST(FusionTextureBake, RoundTripMatchesTheKnownTextureWhereSeen) {
  const Scene& s = scene();
  const BakedTexture& b = frontal_bake();
  ASSERT_EQ(b.texture.size(), cv::Size(kSize, kSize));
  const double seen_share = static_cast<double>(b.summary.seen) / static_cast<double>(b.summary.surface_texels);
  // From the front, the sides of the face are beyond the grazing limit: measured 71 % seen.
  EXPECT_GT(seen_share, 0.65) << b.summary.report();
  const std::vector<int> d = differences(b.texture, s.known, state_is(b, TexelState::seen));
  // Two bilinear resamplings (render, then bake) of blobs ~10 texels wide, seen at ~3 texels per
  // photo pixel, plus two 8-bit roundings: measured mean 0.2, 99th percentile 1 level.
  EXPECT_LT(mean_of(d), 1.5);
  EXPECT_LE(percentile(d, 0.99), 6);
}

// The shift that best aligns a patch of `a` with `b` about texel `centre`, in texels.
cv::Point2d patch_shift(const cv::Mat& a, const cv::Mat& b, cv::Point centre, int half) {
  const cv::Rect r(centre.x - half, centre.y - half, 2 * half, 2 * half);
  cv::Mat fa, fb, ga, gb;
  cv::cvtColor(a(r), ga, cv::COLOR_BGR2GRAY);
  cv::cvtColor(b(r), gb, cv::COLOR_BGR2GRAY);
  ga.convertTo(fa, CV_64F);
  gb.convertTo(fb, CV_64F);
  cv::Mat window;
  cv::createHanningWindow(window, fa.size(), CV_64F);
  return cv::phaseCorrelate(fa, fb, window);
}

TEST(FusionTextureBake, AlignedWithTheKnownTextureAtTheLandmarks) {
  const Scene& s = scene();
  const BakedTexture& b = frontal_bake();
  const cv::Mat seen = state_is(b, TexelState::seen);
  constexpr int kHalf = 32;
  int patches = 0;
  double worst = 0;
  for (int v : s.wireframe.ibug68) {
    const cv::Point c(cvRound(s.wireframe.mesh.uvs(0, v) * kSize - 0.5), cvRound(s.wireframe.mesh.uvs(1, v) * kSize - 0.5));
    if (c.x < kHalf || c.y < kHalf || c.x + kHalf > kSize || c.y + kHalf > kSize) continue;
    // Only where the photo saw nearly the whole patch (not across the lips' or lids' gap).
    if (cv::countNonZero(seen(cv::Rect(c.x - kHalf, c.y - kHalf, 2 * kHalf, 2 * kHalf))) < 0.95 * 4 * kHalf * kHalf) continue;
    const cv::Point2d shift = patch_shift(b.texture, s.known, c, kHalf);
    worst = std::max(worst, std::hypot(shift.x, shift.y));
    ++patches;
  }
  EXPECT_GE(patches, 15);
  // 1.5 px is the pipeline's whole budget (docs/accuracy.md); the bake alone, on the true mesh,
  // must be far inside it: measured at most 0.24 texels (0.07 photo pixels) over 19 patches.
  EXPECT_LT(worst, 0.5) << "over " << patches << " patches";
}

// What a ray from the camera says about a texel: the test's own account of visibility.
struct RayCaster {
  const Eigen::Matrix3Xf& positions;
  const Eigen::Matrix3Xi& triangles;
  std::vector<Eigen::Vector4f> boxes;  // per triangle: x/z and y/z bounds

  RayCaster(const Eigen::Matrix3Xf& p, const Eigen::Matrix3Xi& t) : positions(p), triangles(t) {
    for (int i = 0; i < t.cols(); ++i) {
      Eigen::Vector4f box(INFINITY, -INFINITY, INFINITY, -INFINITY);
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3f q = p.col(t(k, i));
        box = Eigen::Vector4f(std::min(box[0], q.x() / q.z()), std::max(box[1], q.x() / q.z()), std::min(box[2], q.y() / q.z()),
                              std::max(box[3], q.y() / q.z()));
      }
      boxes.push_back(box);
    }
  }

  // The nearest distance along the ray through `target` at which another triangle is hit.
  float nearest_other_hit(const Eigen::Vector3f& target, int own) const {
    const Eigen::Vector3f dir = target.normalized();
    const float u = target.x() / target.z(), v = target.y() / target.z();
    float best = INFINITY;
    for (int i = 0; i < triangles.cols(); ++i) {
      const Eigen::Vector4f& b = boxes[static_cast<std::size_t>(i)];
      if (i == own || u < b[0] || u > b[1] || v < b[2] || v > b[3]) continue;
      // Moller-Trumbore.
      const Eigen::Vector3f a = positions.col(triangles(0, i));
      const Eigen::Vector3f e1 = positions.col(triangles(1, i)) - a, e2 = positions.col(triangles(2, i)) - a;
      const Eigen::Vector3f p = dir.cross(e2);
      const float det = e1.dot(p);
      if (std::abs(det) < 1e-12f) continue;
      const Eigen::Vector3f s = -a;
      const float bu = s.dot(p) / det;
      const Eigen::Vector3f q = s.cross(e1);
      const float bv = dir.dot(q) / det;
      if (bu < 0 || bv < 0 || bu + bv > 1) continue;
      best = std::min(best, e2.dot(q) / det);
    }
    return best;
  }
};

// A texel's point on the posed mesh and its interpolated normal, from its uv on its triangle
// (affine in uv), computed here rather than taken from the baker.
struct TexelPoint {
  Eigen::Vector3f point, normal, face_normal;
};

TexelPoint texel_point(const blend::Mesh& m, const Eigen::Matrix3Xf& posed, const Eigen::Matrix3Xf& normals, int t, int x, int y) {
  const Eigen::Vector2f uv((x + 0.5f) / kSize, (y + 0.5f) / kSize);
  const Eigen::Vector3i tri = m.triangles.col(t);
  Eigen::Matrix2f e;
  e << m.uvs.col(tri[1]) - m.uvs.col(tri[0]), m.uvs.col(tri[2]) - m.uvs.col(tri[0]);
  const Eigen::Vector2f w = e.inverse() * (uv - m.uvs.col(tri[0]));
  const Eigen::Vector3f bary(1 - w.x() - w.y(), w.x(), w.y());
  TexelPoint out{Eigen::Vector3f::Zero(), Eigen::Vector3f::Zero(), Eigen::Vector3f::Zero()};
  for (int k = 0; k < 3; ++k) out.point += bary[k] * posed.col(tri[k]), out.normal += bary[k] * normals.col(tri[k]);
  out.face_normal = (posed.col(tri[1]) - posed.col(tri[0])).cross(posed.col(tri[2]) - posed.col(tri[0]));
  return out;
}

TEST(FusionTextureBake, VisibilityAgreesWithRaysCastAgainstTheMesh) {
  const Scene& s = scene();
  const BakedTexture b = s.baker.bake(s.turned.positions, s.turned.photo, kCamera);
  const blend::Mesh& m = s.wireframe.mesh;
  Eigen::Matrix3Xf normals;
  blend::compute_normals(s.turned.positions, m.triangles, &normals);
  const RayCaster rays(s.turned.positions, m.triangles);
  const double cos_limit = std::cos(s.baker.options().max_view_angle_deg * M_PI / 180);
  int faces_away = 0, hidden = 0, hidden_unseen = 0, visible = 0, visible_seen = 0;
  for (int y = 4; y < kSize; y += 8) {
    for (int x = 4; x < kSize; x += 8) {
      const int t = s.baker.texel_triangles().at<int>(y, x);
      if (t < 0) continue;
      const TexelPoint p = texel_point(m, s.turned.positions, normals, t, x, y);
      const TexelState state = static_cast<TexelState>(b.state.at<uchar>(y, x));
      if (p.face_normal.dot(p.point) >= 0) {
        ++faces_away;
        EXPECT_EQ(static_cast<int>(state), static_cast<int>(TexelState::back_facing)) << x << "," << y;
        continue;
      }
      if (-p.normal.normalized().dot(p.point.normalized()) < cos_limit + 0.02) continue;  // grazing, or near the limit
      const float hit = rays.nearest_other_hit(p.point, t);
      // Clearly in front (3 mm and more) or clearly nothing in front; in between is the tolerance.
      if (hit < p.point.norm() - 0.003f) {
        ++hidden;
        hidden_unseen += state != TexelState::seen;
      } else if (hit > p.point.norm() - 0.0002f) {
        ++visible;
        visible_seen += state == TexelState::seen;
      }
    }
  }
  // Every texel the baker calls occluded has the mesh in front of it (by more than 0.5 mm).
  int occluded = 0, occluded_confirmed = 0;
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      if (b.state.at<uchar>(y, x) != static_cast<int>(TexelState::occluded)) continue;
      const int t = s.baker.texel_triangles().at<int>(y, x);
      const TexelPoint p = texel_point(m, s.turned.positions, normals, t, x, y);
      ++occluded;
      occluded_confirmed += rays.nearest_other_hit(p.point, t) < p.point.norm() - 0.0005f;
    }
  }
  ASSERT_GT(faces_away, 1000);
  ASSERT_GT(hidden, 15);
  ASSERT_GT(visible, 3000);
  ASSERT_GT(occluded, 1000);
  // A hidden texel is never baked from its occluder. A visible one may be given up within a pixel
  // of an occluding edge or of the mesh's outline (the bilinear footprint): measured 99.3 % kept.
  EXPECT_EQ(hidden_unseen, hidden);
  EXPECT_GT(static_cast<double>(visible_seen) / visible, 0.97) << visible_seen << " of " << visible;
  // The footprint test calls a texel next to an occluding edge occluded too: measured 95 % confirmed.
  EXPECT_GT(static_cast<double>(occluded_confirmed) / occluded, 0.9) << occluded_confirmed << " of " << occluded;
}

TEST(FusionTextureBake, UnseenTexelsAreFilledFromTheNeutral) {
  const Scene& s = scene();
  const BakedTexture b = s.baker.bake(s.turned.positions, s.turned.photo, kCamera, &frontal_bake());
  const cv::Mat unseen = b.state > static_cast<int>(TexelState::seen);
  ASSERT_GT(cv::countNonZero(unseen), 10000);
  EXPECT_EQ(b.summary.filled_from_neutral, cv::countNonZero(unseen));
  cv::Mat diff;
  cv::absdiff(b.texture, frontal_bake().texture, diff);
  cv::Mat unseen_diff;
  diff.copyTo(unseen_diff, unseen);
  EXPECT_EQ(cv::countNonZero(unseen_diff.reshape(1)), 0) << "an unseen texel differs from the neutral's";
  // Same light in both photos: the fitted correction is the identity within its noise.
  ASSERT_TRUE(b.colour.fitted) << b.colour.report();
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(b.colour.gain[c], 1.0, 0.02) << b.colour.report();
    EXPECT_NEAR(b.colour.offset[c], 0.0, 3.0) << b.colour.report();
  }
}

TEST(FusionTextureBake, ColourCorrectionUndoesAGainAndOffsetOfThePhoto) {
  const Scene& s = scene();
  const cv::Vec3d gain(0.85, 1.1, 0.93), offset(12, -8, 5);
  cv::Mat photo = s.frontal.photo.clone();
  photo.forEach<cv::Vec3b>([&](cv::Vec3b& p, const int*) {
    for (int c = 0; c < 3; ++c) p[c] = cv::saturate_cast<uchar>(gain[c] * p[c] + offset[c]);
  });
  // A shadow on the forehead: texels the light changed otherwise, which the robust fit must reject.
  Eigen::Vector3f forehead = Eigen::Vector3f::Zero();
  for (int v : s.wireframe.rigid_regions.at("forehead")) forehead += s.frontal.positions.col(v);
  forehead /= static_cast<float>(s.wireframe.rigid_regions.at("forehead").size());
  const Eigen::Vector2d at = *kCamera.project(forehead.cast<double>());
  cv::Mat shadow = cv::Mat::zeros(photo.size(), CV_8U);
  cv::circle(shadow, cv::Point(cvRound(at.x()), cvRound(at.y())), 12, cv::Scalar(255), cv::FILLED);
  photo.setTo(cv::Scalar(30, 30, 30), shadow);

  const BakedTexture b = s.baker.bake(s.frontal.positions, photo, kCamera, &frontal_bake());
  ASSERT_TRUE(b.colour.fitted);
  for (int c = 0; c < 3; ++c) {
    // The inverse of the change; 8-bit rounding of the changed photo leaves ~0.3 levels of noise
    // on ~10^5 texels, so 0.5 % and 1 level are generous.
    EXPECT_NEAR(b.colour.gain[c], 1 / gain[c], 0.005 / gain[c]) << b.colour.report();
    EXPECT_NEAR(b.colour.offset[c], -offset[c] / gain[c], 1.0) << b.colour.report();
  }
  // Away from the shadow, the corrected texture is the neutral's within two roundings.
  cv::Mat seen = state_is(b, TexelState::seen) & state_is(frontal_bake(), TexelState::seen);
  cv::Mat shadowed = cv::Mat::zeros(seen.size(), CV_8U);
  cv::Mat dark;
  cv::inRange(b.texture, cv::Scalar(0, 0, 0), cv::Scalar(60, 60, 60), dark);
  cv::dilate(dark, shadowed, cv::Mat(), cv::Point(-1, -1), 8);
  const std::vector<int> d = differences(b.texture, frontal_bake().texture, seen & ~shadowed);
  EXPECT_LT(mean_of(d), 0.8);
  EXPECT_LE(percentile(d, 0.99), 2);
}

TEST(FusionTextureBake, SurfaceAndGutterOfAPlainFaceArePlain) {
  const Scene& s = scene();
  const cv::Scalar skin(90, 120, 180);
  const Pose plain = render(s.wireframe, cv::Mat(kSize, kSize, CV_8UC3, skin), 0.0);
  const BakedTexture b = s.baker.bake(plain.positions, plain.photo, kCamera);
  const cv::Mat surface = b.state != static_cast<int>(TexelState::no_surface);
  cv::Mat gutter;
  cv::dilate(surface, gutter, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(9, 9)));  // gutter_px 4
  cv::Mat off;
  cv::inRange(b.texture, skin - cv::Scalar(1, 1, 1), skin + cv::Scalar(1, 1, 1), off);
  // No black from the photo's background at the outline, in the unseen fill or in the gutter.
  EXPECT_EQ(cv::countNonZero(gutter & ~off), 0);
  EXPECT_GT(b.summary.filled_from_surroundings, 0);
  // Beyond the gutter the texture stays black.
  cv::Mat far_out = ~gutter;
  EXPECT_EQ(cv::countNonZero(far_out & off), 0);
}

TEST(FusionTextureBake, GreyPhotoBakesToEqualChannels) {
  const Scene& s = scene();
  cv::Mat grey;
  cv::cvtColor(s.frontal.photo, grey, cv::COLOR_BGR2GRAY);
  const BakedTexture b = s.baker.bake(s.frontal.positions, grey, kCamera);
  ASSERT_EQ(b.texture.type(), CV_8UC3);
  std::vector<cv::Mat> c;
  cv::split(b.texture, c);
  EXPECT_EQ(cv::countNonZero(c[0] != c[1]) + cv::countNonZero(c[1] != c[2]), 0);
  EXPECT_EQ(cv::countNonZero(b.state != frontal_bake().state), 0);
}

TEST(FusionTextureBake, RigBakeGoesThroughThePhotoDevice) {
  const Scene& s = scene();
  Rig rig;
  RigDevice photo;
  photo.name = "photo";
  photo.model = kCamera;
  photo.rig_from_device = Rigid3d(Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY())), Eigen::Vector3d(0.02, -0.01, 0.03));
  rig.devices.push_back(photo);
  const Eigen::Matrix3f r = photo.rig_from_device.rotation.toRotationMatrix().cast<float>();
  const Eigen::Matrix3Xf in_rig = (r * s.frontal.positions).colwise() + photo.rig_from_device.translation.cast<float>();
  const BakedTexture b = s.baker.bake(in_rig, s.frontal.photo, rig);
  // Float round trip through the rig frame: a texel's projection moves by ~1e-5 px at most.
  EXPECT_LT(cv::countNonZero(b.state != frontal_bake().state), 20);
  cv::Mat diff;
  cv::absdiff(b.texture, frontal_bake().texture, diff);
  std::vector<cv::Mat> channels;
  cv::split(diff, channels);
  double worst = 0;
  cv::minMaxLoc(cv::max(cv::max(channels[0], channels[1]), channels[2]), nullptr, &worst, nullptr, nullptr,
                state_is(b, TexelState::seen) & state_is(frontal_bake(), TexelState::seen));
  EXPECT_LE(worst, 1);
  Rig no_photo;
  EXPECT_EQ(test::thrown_kind([&] { s.baker.bake(in_rig, s.frontal.photo, no_photo); }), ErrorKind::inconsistent);
}

TEST(FusionTextureBake, NothingBeyondTheLensFoldIsSeen) {
  // k1 = -0.5 folds back at radius 0.82 (x/z): a face at radius 1.1..1.5, 50 degrees off the
  // axis, would project into the image though no lens sees it there.
  const CameraModel folding(640, 512, {1000, 1000, 319.5, 255.5, -0.5, 0, 0, 0, 0});
  const Scene& s = scene();
  const Eigen::Matrix3Xf aside = s.frontal.positions.colwise() + Eigen::Vector3f(0.585f, 0, 0);
  int in_image = 0;
  for (int v = 0; v < aside.cols(); ++v)
    if (const auto px = folding.project(aside.col(v).cast<double>()); px && folding.in_image(*px)) ++in_image;
  ASSERT_GT(in_image, 1000);  // the lens model alone would put these on the photo
  const BakedTexture b = s.baker.bake(aside, s.frontal.photo, folding);
  EXPECT_EQ(b.summary.seen, 0);
  EXPECT_GT(b.summary.off_image, 100000);
}

TEST(FusionTextureBake, BadInputsAreRefused) {
  const Scene& s = scene();
  const cv::Mat small(100, 100, CV_8UC3, cv::Scalar(0));
  EXPECT_EQ(test::thrown_kind([&] { s.baker.bake(s.frontal.positions, small, kCamera); }), ErrorKind::inconsistent);
  EXPECT_EQ(test::thrown_kind([&] { s.baker.bake(s.frontal.positions.leftCols(468), s.frontal.photo, kCamera); }),
            ErrorKind::inconsistent);
  BakedTexture wrong_neutral;
  wrong_neutral.texture = cv::Mat(512, 512, CV_8UC3, cv::Scalar(0));
  EXPECT_EQ(test::thrown_kind([&] { s.baker.bake(s.frontal.positions, s.frontal.photo, kCamera, &wrong_neutral); }),
            ErrorKind::inconsistent);
  TextureBakeOptions bad;
  bad.max_view_angle_deg = 95;
  EXPECT_EQ(test::thrown_kind([&] {
              const TextureBaker baker(s.wireframe, bad);
              (void)baker;
            }),
            ErrorKind::usage);
}

}  // namespace
}  // namespace facecap::fusion
