// The virtual subject looks like a face where it should: its albedo sits on its geometry (lips
// on the lips), its eyes close, and the landmarks it reports are the ones a camera can see.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "facecap/sim/virtual_rig.h"

namespace facecap::sim {
namespace {

// Linear BGR albedo of a face at a surface point (bilinear, glTF uv: v down from the top).
cv::Vec3f albedo_at(const Subject& subject, const FaceState& face, const SurfacePoint& p) {
  const Eigen::Vector2f uv = subject.uv(p);
  cv::Mat one;
  const cv::Mat map_x(1, 1, CV_32F, cv::Scalar(uv.x() * face.albedo.cols - 0.5f));
  const cv::Mat map_y(1, 1, CV_32F, cv::Scalar(uv.y() * face.albedo.rows - 0.5f));
  cv::remap(face.albedo, one, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return one.at<cv::Vec3f>(0, 0);
}

// Redness: red over green, which shading and exposure do not change.
double redness(const cv::Vec3f& bgr) { return bgr[2] / std::max(1e-6f, bgr[1]); }

double mean_redness(const Subject& s, const FaceState& f, std::initializer_list<int> ids) {
  double sum = 0;
  for (int i : ids) sum += redness(albedo_at(s, f, f.landmarks[i]));
  return sum / double(ids.size());
}

class SimSubject : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    SimOptions o;
    o.set_noise(false);
    rig_ = new VirtualRig(o);
  }
  static void TearDownTestSuite() {
    delete rig_;
    rig_ = nullptr;
  }
  static VirtualRig* rig_;
};
VirtualRig* SimSubject::rig_ = nullptr;

TEST_F(SimSubject, LipsAreRedderThanChinNoseAndCheeks) {
  const Subject& s = rig_->subject();
  const FaceState f = s.face("neutral");
  // Inner and mid-outer lip points (the outer corners 48 and 54 sit on the lip's edge).
  const double lips = mean_redness(s, f, {50, 51, 52, 56, 57, 58, 61, 62, 63, 65, 66, 67});
  const double chin = mean_redness(s, f, {7, 8, 9});
  const double nose = mean_redness(s, f, {28, 29, 30});
  const double cheeks = mean_redness(s, f, {3, 13});
  std::printf("red/green: lips %.3f, chin %.3f, nose %.3f, cheeks %.3f\n", lips, chin, nose, cheeks);
  // The scan's lips are clearly red (red/green ~1.5 in the photograph) and its skin much less so
  // (~1.2, with the beard's grey on the chin). With the texture's v axis read upside down the
  // lips' texels land on the chin and bearded skin lands on the lips, and this fails.
  EXPECT_GT(lips, chin + 0.12);
  EXPECT_GT(lips, nose + 0.12);
  EXPECT_GT(lips, cheeks + 0.12);
}

// Distances between paired upper and lower lid landmarks (iBUG 37-41, 38-40, 43-47, 44-46), mm.
std::vector<double> lid_gaps_mm(const Subject& s, const FaceState& f) {
  std::vector<double> out;
  for (auto [upper, lower] : {std::pair{37, 41}, std::pair{38, 40}, std::pair{43, 47}, std::pair{44, 46}})
    out.push_back(1000 * (s.point(f, f.landmarks[upper]) - s.point(f, f.landmarks[lower])).norm());
  return out;
}

TEST_F(SimSubject, EyesCloseBringsTheLidsTogetherOverTheEye) {
  const Subject& s = rig_->subject();
  const FaceState open = s.face("neutral"), half = s.face("eyes_close", 0.5), shut = s.face("eyes_close");
  const auto gap_open = lid_gaps_mm(s, open), gap_half = lid_gaps_mm(s, half), gap_shut = lid_gaps_mm(s, shut);
  for (std::size_t k = 0; k < gap_open.size(); ++k) {
    std::printf("lid gap %zu: open %.2f mm, half-blink %.2f mm, shut %.2f mm\n", k, gap_open[k], gap_half[k], gap_shut[k]);
    // An adult's open eye is 8-11 mm high at its middle; the template points a third of the way
    // from the corners are somewhat less apart.
    EXPECT_GT(gap_open[k], 3.5);
    // Half-way through a blink the lids are about half as far apart.
    EXPECT_NEAR(gap_half[k], 0.5 * gap_open[k], 0.2 * gap_open[k]);
    // Shut: both margins on the seam. 0.3 mm allows the landmarks being cast to the mesh from
    // the reference view (a fraction of a pixel there, 0.31 mm per pixel).
    EXPECT_LT(gap_shut[k], 0.3);
  }

  // In the photo the open eye shows the dark iris between the lids and the shut one skin: the
  // eye's centre against a cheek point of the same picture (albedo and light, not exposure).
  const RigDevice& photo = rig_->rig().require("photo");
  const Rigid3d pose = rig_->head_pose(0, false), photo_from_rig = photo.rig_from_device.inverse();
  auto brightness = [&](const cv::Mat& grey, const Eigen::Vector3d& head_point) {
    const auto px = photo.model.project(photo_from_rig * (pose * head_point));
    EXPECT_TRUE(px.has_value());
    const cv::Rect r(cvRound(px->x()) - 2, cvRound(px->y()) - 2, 5, 5);
    return cv::mean(grey(r))[0];
  };
  for (const FaceState* f : {&open, &shut}) {
    cv::Mat grey;
    cv::cvtColor(rig_->photo(s.surface(*f, pose), 1), grey, cv::COLOR_BGR2GRAY);
    for (int o : {36, 42}) {
      // A point on the iris of the open eye: 40% of the way from the middle of its opening to
      // its upper margin (the iris, 11.6 mm across, fills the opening's height). Shut, the same
      // skin point is on the upper lid, clear of the lashes along the seam. Taken from the open
      // face's landmarks for both, so the same point of skin is compared.
      Eigen::Vector3d upper = Eigen::Vector3d::Zero(), lower = Eigen::Vector3d::Zero();
      for (int i : {o + 1, o + 2}) upper += 0.5 * s.point(*f, open.landmarks[i]);
      for (int i : {o + 4, o + 5}) lower += 0.5 * s.point(*f, open.landmarks[i]);
      const Eigen::Vector3d centre = 0.5 * (upper + lower) + 0.4 * (upper - 0.5 * (upper + lower));
      const Eigen::Vector3d cheek = s.point(*f, open.landmarks[o == 36 ? 3 : 13]) * 0.3 + s.point(*f, open.landmarks[o == 36 ? 31 : 35]) * 0.7;
      const double eye = brightness(grey, centre), skin = brightness(grey, cheek);
      std::printf("%s eye %d: centre %.1f, cheek %.1f\n", f->expression.c_str(), o, eye, skin);
      // Iris albedo is ~0.07 against skin's ~0.3-0.4: an open eye's centre is far darker than
      // the cheek. Shut, the lid's skin is there, a little darker than the cheek (lashes, the
      // lid's crease and its slant away from the key light).
      if (f == &open) EXPECT_LT(eye, 0.45 * skin);
      else EXPECT_GT(eye, 0.6 * skin);
    }
  }
}

TEST_F(SimSubject, LandmarksTurnedAwayOrBehindTheNoseAreNotSeen) {
  const Subject& s = rig_->subject();
  const FaceState f = s.face("neutral");
  const Rigid3d front = default_head_pose(0.7);
  const auto seen_front = rig_->sees("photo", s.surface(f, front), f.landmarks);
  ASSERT_EQ(seen_front.size(), 68u);
  // Face on, everything inside the face outline is in view: brows, eyes, nose, lips.
  for (int i = 17; i < 68; ++i) EXPECT_TRUE(seen_front[i]) << "landmark " << i << " face on";
  // The head turned 70 degrees to the photo camera's right (the subject's left cheek towards
  // it): the far eye's outer corner (36) is behind the nose bridge and the far jaw line faces
  // away; the near eye's outer corner (45) and the near jaw line stay in view.
  Rigid3d turned = front;
  turned.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(70 * M_PI / 180, Eigen::Vector3d::UnitY()));
  // About the head's centre, ~9 cm behind the nose tip, which stays where it was.
  const Eigen::Vector3d centre(0, 0, 0.09);
  turned.translation = Eigen::Vector3d(0, 0, 0.7) + centre - turned.rotation * centre;
  const auto seen_turned = rig_->sees("photo", s.surface(f, turned), f.landmarks);
  int far_jaw_seen = 0, near_jaw_seen = 0;
  for (int i = 0; i <= 4; ++i) far_jaw_seen += seen_turned[i];
  for (int i = 12; i <= 16; ++i) near_jaw_seen += seen_turned[i];
  EXPECT_FALSE(seen_turned[36]);
  EXPECT_TRUE(seen_turned[45]);
  EXPECT_EQ(far_jaw_seen, 0);
  EXPECT_GE(near_jaw_seen, 4);
}

// The true wrinkle polylines run the whole length of the grooves drawn in the albedo (and pressed
// into the geometry from the same drawing): at each open polyline's two ends, the groove fades
// to half its depth where the polyline ends. The groove is read back from the albedo as the
// darkening against the neutral face (the subject darkens a groove by half its depth).
TEST_F(SimSubject, WrinklePolylinesEndWhereTheirDrawnGroovesEnd) {
  const Subject& s = rig_->subject();
  const FaceState neutral = s.face("neutral");
  int ends_checked = 0;
  double worst = 0;
  // Not cheek_raise: it narrows the eyes, and against the neutral's open eye the skin that then
  // covers the white of the eye reads as a deep groove all around its crow's feet.
  for (const char* expression : {"brow_raise", "brow_knit", "nose_wrinkle", "upper_lip_raise", "mouth_stretch", "eyes_close"}) {
    const FaceState f = s.face(expression);
    cv::Mat ratio;
    cv::divide(f.albedo, cv::max(neutral.albedo, cv::Scalar::all(1e-4)), ratio);
    cv::Mat groove;
    cv::cvtColor(ratio, groove, cv::COLOR_BGR2GRAY);
    groove = 2.0 * (1.0 - groove);  // 1 - depth/2 -> depth
    auto depth_at = [&](const Eigen::Vector2f& t) {
      cv::Mat one;
      const cv::Mat mx(1, 1, CV_32F, cv::Scalar(t.x())), my(1, 1, CV_32F, cv::Scalar(t.y()));
      cv::remap(groove, one, mx, my, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
      return one.at<float>(0, 0);
    };
    auto texel = [&](const SurfacePoint& p) {
      const Eigen::Vector2f uv = s.uv(p);
      return Eigen::Vector2f(uv.x() * groove.cols - 0.5f, uv.y() * groove.rows - 0.5f);
    };
    for (const WrinklePolyline& w : f.wrinkles) {
      ASSERT_GE(w.points.size(), 3u) << w.region;
      const Eigen::Vector2f first = texel(w.points.front()), last = texel(w.points.back());
      if ((first - last).norm() < 3) continue;  // a closed loop (the chin's pits) has no end
      for (int end = 0; end < 2; ++end) {
        const Eigen::Vector2f tip = end ? last : first;
        // The line's direction at its end: from the nearest polyline point at least 3 texels
        // back (the points are cast from whole pixels of the subject's reference view, so the
        // last step alone can be a texel or none).
        Eigen::Vector2f before = tip;
        for (std::size_t k = 1; k < w.points.size() && (before - tip).norm() < 3; ++k)
          before = texel(end ? w.points[w.points.size() - 1 - k] : w.points[k]);
        // Past a seam of the texture atlas (the subject cuts its drawing where one step jumps
        // more than 6 texels) the direction means nothing.
        if ((tip - before).norm() > 8) continue;
        // Where another line's groove runs within a few blur widths, the two grooves merge and
        // the fade says nothing about this line's end (the crow's feet meet at the eye corner).
        bool crowded = false;
        for (const WrinklePolyline& other : f.wrinkles)
          if (&other != &w)
            for (const SurfacePoint& p : other.points) crowded = crowded || (texel(p) - tip).norm() < 8;
        if (crowded) continue;
        const Eigen::Vector2f out = (tip - before).normalized();
        // The groove's depth 3 texels inside the line, then where along the line's direction it
        // falls to half of that (the drawn line's end, blurred by the groove's 1.1-texel profile).
        const float inside = depth_at(tip - 3 * out);
        ASSERT_GT(inside, 0.1f) << expression << " " << w.region << ": no groove inside the line's end";
        float fade = 99;
        for (float a = -3; a <= 6; a += 0.05f)
          if (depth_at(tip + a * out) < 0.5f * inside) {
            fade = a;
            break;
          }
        ++ends_checked;
        worst = std::max(worst, double(std::abs(fade)));
        // Tolerance: one texel (~0.35 mm on the face, ~1.2 px in the photo); the fade's own
        // place is sharp to a fraction of that. A polyline that stops one drawn step short
        // (0.3-2 mm) misses it by several texels on the long lines.
        EXPECT_LT(std::abs(fade), 1.0f) << expression << " " << w.region << (end ? " last" : " first") << " point";
        std::printf("%s %s %s: groove fades %.2f texels past the polyline's end (depth inside %.2f, tip %.1f %.1f)\n",
                    expression, w.region.c_str(), end ? "last" : "first", fade, inside, tip.x(), tip.y());
      }
    }
  }
  std::printf("%d wrinkle ends, worst %.2f texels\n", ends_checked, worst);
  EXPECT_GE(ends_checked, 20);
}

// The mouth has an inside: shut, the lips and cheeks hide it entirely (the photo is the same
// with it or without it); open (viseme_aa), the photo camera sees a dark red cavity between the
// lips where the scan's lips alone leave a hole, and the range camera a surface behind the lips.
TEST_F(SimSubject, AnOpenMouthShowsItsInsideAndAShutOneHidesIt) {
  const Subject& s = rig_->subject();
  const int skin_vertices = s.rest_mesh().vertex_count(), skin_triangles = s.rest_mesh().triangle_count();
  auto without_mouth = [&](Surface surface) {
    blend::Mesh& m = surface.mesh;
    m.positions.conservativeResize(3, skin_vertices);
    m.normals.conservativeResize(3, skin_vertices);
    m.uvs.conservativeResize(2, skin_vertices);
    m.triangles.conservativeResize(3, skin_triangles);
    return surface;
  };
  const Rigid3d pose = rig_->head_pose(0, false);
  const Surface shut = s.surface(s.face("neutral"), pose);
  ASSERT_EQ(shut.mesh.vertex_count(), skin_vertices + s.mouth_mesh().vertex_count());
  const cv::Mat with = rig_->photo(shut, 1), without = rig_->photo(without_mouth(shut), 1);
  EXPECT_EQ(cv::norm(with, without, cv::NORM_INF), 0.0) << "the mouth's inside shows through a shut mouth";

  const FaceState open = s.face("viseme_aa");
  const Surface surface = s.surface(open, pose);
  const RigDevice& photo = rig_->rig().require("photo");
  // The middle of the opening: half-way between the inner lips' middles (iBUG 62 and 66).
  const Eigen::Vector3d gap = pose * (0.5 * (s.point(open, open.landmarks[62]) + s.point(open, open.landmarks[66])));
  const auto px = photo.model.project(photo.rig_from_device.inverse() * gap);
  ASSERT_TRUE(px.has_value());
  const cv::Rect r(cvRound(px->x()) - 2, cvRound(px->y()) - 2, 5, 5);
  const cv::Scalar inside = cv::mean(rig_->photo(surface, 1)(r));
  const cv::Scalar lip = cv::mean(with(cv::Rect(r.x, r.y, 5, 5)));  // the same pixels, mouth shut: lips
  std::printf("open mouth BGR %.0f %.0f %.0f, shut (lips) %.0f %.0f %.0f\n", inside[0], inside[1], inside[2], lip[0], lip[1], lip[2]);
  // A cavity out of the light: darker than the lips, and red (not the backdrop's grey, not skin).
  EXPECT_LT(inside[2], 0.6 * lip[2]);
  EXPECT_GT(inside[2], 1.5 * inside[1]);
  // The range camera sees a surface there, behind the lips (not NaN: not through the head).
  const RigDevice& range = rig_->rig().require("range_camera");
  const Eigen::Vector3d gap_in_range = range.rig_from_device.inverse() * gap;
  const auto rpx = range.model.project(gap_in_range);
  ASSERT_TRUE(rpx.has_value());
  const ProjectedScan scan = rig_->projected_scan(surface);
  const float depth = scan.true_depth().at<float>(cvRound(rpx->y()), cvRound(rpx->x()));
  ASSERT_TRUE(std::isfinite(depth));
  // 1-6 cm behind the opening between the lips: the bag's front is ~2 cm behind the closed lips.
  EXPECT_GT(depth, gap_in_range.z() + 0.005);
  EXPECT_LT(depth, gap_in_range.z() + 0.06);
}

}  // namespace
}  // namespace facecap::sim
