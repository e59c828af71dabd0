// Skin tones of the virtual subject (sim/skin_tone.h): the six Fitzpatrick types span a lab's
// subjects from very light to very dark in the rendered photo, and change colour the way melanin
// does, not as a grey scale.
//
// The measure: CIELAB L* of the cheeks in the neutral photo under the default studio light, the
// mean over a 10 mm square on each cheek (both cheeks, since the key light falls from one side).
// L* needs a reference white under the same light, as a colour chart's white patch gives a lab:
// here the rig's grey card (virtual_rig.h: reflectance 0.7, near the subject's distance, facing the
// camera within 12 degrees) rendered by the same camera and scaled to white. The photo is read
// through the still camera's response (a 2.2 power) back to linear light. Each patch sits on the
// cheekbone, at the centroid of the jaw line's landmark 1, the nose wing's 31 and the eye's outer
// corner 36 (15, 35 and 45 on the other side; iBUG, 0-based), located through the true landmarks:
// grading, not an input of the code under test.
#include <gtest/gtest.h>

#include <array>
#include <iostream>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "facecap/core/error.h"
#include "facecap/sim/skin_tone.h"
#include "facecap/sim/virtual_rig.h"

namespace facecap::sim {
namespace {

struct CheekColour {
  double lightness = 0;  // L*, mean over both patches
  cv::Vec3d linear;      // mean linear BGR over both patches
};

// A 10 mm square of the photo around the photo pixel of `point` (rig frame).
cv::Rect patch_around(const RigDevice& photo, const Eigen::Vector3d& rig_point) {
  const Eigen::Vector3d p = photo.rig_from_device.inverse() * rig_point;
  const auto px = photo.model.project(p);
  EXPECT_TRUE(px.has_value());
  const int half = std::max(1, static_cast<int>(std::lround(0.5 * 0.010 * photo.model.fx() / p.z())));
  return cv::Rect(static_cast<int>(std::lround(px->x())) - half, static_cast<int>(std::lround(px->y())) - half, 2 * half + 1,
                  2 * half + 1);
}

// The photo in linear light (the still camera's 2.2 response undone), 0..1.
cv::Mat linear_photo(VirtualRig& rig, const Surface& surface) {
  cv::Mat linear;
  rig.photo(surface, 1).convertTo(linear, CV_32FC3, 1.0 / 255);
  cv::pow(linear, 2.2, linear);
  return linear;
}

// CIE 1976 L* of relative luminance y (the reference white's is 1).
double lightness(double y) { return y > 216.0 / 24389 ? 116 * std::cbrt(y) - 16 : 24389.0 / 27 * y; }

// Relative luminance of linear BGR (sRGB primaries).
double luminance(const cv::Vec3d& bgr) { return 0.0722 * bgr[0] + 0.7152 * bgr[1] + 0.2126 * bgr[2]; }

CheekColour cheek_colour(SkinType skin) {
  SimOptions o;
  o.rig.set_camera_size(320, 256);
  o.skin = skin;
  VirtualRig rig(o);
  const Subject& subject = rig.subject();
  const FaceState face = subject.face("neutral");
  const Rigid3d pose = rig.head_pose(0, false);
  const cv::Mat photo = linear_photo(rig, subject.surface(face, pose));
  const cv::Mat card = linear_photo(rig, rig.plane_surface());
  const cv::Rect middle(card.cols / 2 - 5, card.rows / 2 - 5, 11, 11);
  const double white = luminance(cv::Vec3d(cv::mean(card(middle)).val)) / 0.7;
  const RigDevice& camera = rig.rig().require("photo");
  CheekColour out;
  for (const auto& corners : {std::array<int, 3>{1, 31, 36}, std::array<int, 3>{15, 35, 45}}) {
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const int i : corners) centroid += subject.point(face, face.landmarks[i]) / 3;
    const cv::Rect r = patch_around(camera, pose * centroid) & cv::Rect(0, 0, photo.cols, photo.rows);
    EXPECT_GT(r.area(), 9);
    double l = 0;  // the mean of the patch's pixels' L*
    for (int y = r.y; y < r.y + r.height; ++y)
      for (int x = r.x; x < r.x + r.width; ++x) l += lightness(luminance(photo.at<cv::Vec3f>(y, x)) / white) / r.area();
    out.lightness += l / 2;
    const cv::Scalar m = cv::mean(photo(r));
    out.linear += cv::Vec3d(m[0], m[1], m[2]) / 2;
  }
  return out;
}

// Types I..VI: cheek L* from 75 or above down to 30 or below, each type darker than the one
// before, and browner: melanin absorbs blue several times more than red (lambda^-3.3), so the
// cheek's red over blue grows with the type, where a grey scale of the photograph would keep it.
// (It grows up to type V; on VI the surface's own reflection, the same in every channel, is a
// good part of the blue that comes back, so the ratio falls again but stays far above type I's.)
TEST(SimSkinTone, SixTypesSpanVeryLightToVeryDarkAndRedden) {
  std::array<CheekColour, 6> cheek;
  for (int t = 1; t <= 6; ++t) {
    cheek[t - 1] = cheek_colour(t);
    std::cout << "type " << skin_type_name(t) << ": cheek L* " << cheek[t - 1].lightness << ", red/blue "
              << cheek[t - 1].linear[2] / cheek[t - 1].linear[0] << "\n";
  }
  EXPECT_GE(cheek[0].lightness, 75);
  EXPECT_LE(cheek[5].lightness, 30);
  for (int t = 1; t < 6; ++t) {
    EXPECT_LT(cheek[t].lightness, cheek[t - 1].lightness - 3) << "type " << skin_type_name(t + 1);
    const auto red_over_blue = [&](int i) { return cheek[i].linear[2] / cheek[i].linear[0]; };
    if (t < 5) {
      EXPECT_GT(red_over_blue(t), red_over_blue(t - 1)) << "type " << skin_type_name(t + 1);
    }
    EXPECT_GT(red_over_blue(t), 1.3 * red_over_blue(0)) << "type " << skin_type_name(t + 1);
  }
}

// The model itself: more melanin, less light back in every channel and far less in blue; the
// estimate finds the chromophores it was given; darker skin spreads the light less far.
TEST(SimSkinTone, ChromophoreModelIsMonotoneAndInvertible) {
  for (int t = 1; t <= 6; ++t) {
    const Chromophores c = fitzpatrick_chromophores(t);
    const Chromophores back = estimate_chromophores(skin_reflectance(c));
    EXPECT_NEAR(std::log(back.melanin), std::log(c.melanin), 0.03) << "type " << t;
    // Blood shows through dark skin's melanin only faintly: its estimate is the looser.
    EXPECT_NEAR(std::log(back.blood), std::log(c.blood), 0.1) << "type " << t;
    if (t == 1) continue;
    const Chromophores lighter = fitzpatrick_chromophores(t - 1);
    // The light from under the surface (the surface's share is the same for every tone).
    const cv::Vec3d r = skin_reflectance(c) - cv::Vec3d::all(kSkinSurfaceReflectance);
    const cv::Vec3d l = skin_reflectance(lighter) - cv::Vec3d::all(kSkinSurfaceReflectance);
    for (int ch = 0; ch < 3; ++ch) EXPECT_LT(r[ch], l[ch]) << "type " << t << " channel " << ch;
    EXPECT_LT(r[0] / l[0], r[2] / l[2]) << "type " << t << ": melanin absorbs blue more than red";
    EXPECT_LT(spread_scale(c, lighter), 1.0) << "type " << t;
  }
}

TEST(SimSkinTone, NamesParseAndBadOnesAreUsageErrors) {
  EXPECT_EQ(parse_skin_type("VI", "--skin"), 6);
  EXPECT_EQ(parse_skin_type("3", "--skin"), 3);
  EXPECT_EQ(parse_skin_type("scan", "--skin"), kScanSkin);
  try {
    parse_skin_type("VII", "--skin");
    FAIL() << "VII parsed";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::usage);
    EXPECT_NE(std::string(e.what()).find("--skin"), std::string::npos);
  }
}

}  // namespace
}  // namespace facecap::sim
