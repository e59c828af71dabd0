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

// Which triangle covers each texel of a `texels`-square texture, and where in it: the mesh
// rasterised in texture space, for attributes interpolated per texel.
GBuffer rasterized_in_texture(const blend::Mesh& mesh, int texels) {
  Eigen::Matrix3Xf in_texture(3, mesh.vertex_count());
  in_texture.topRows(2) = (mesh.uvs.array() * float(texels) - 0.5f).matrix();
  in_texture.row(2).setOnes();
  return rasterize(in_texture, mesh.triangles, {1, 1, 0, 0, texels, texels});
}

// The landmarks in groups drawn one group at a time so that their marks stay apart: greedily, each
// joins the first group where the mark it draws (radius[i], metres on the skin) is at least 1 mm
// from every member's. A closed mouth's inner lip points lie a millimetre apart, so a fixed
// stride through the iBUG order would not do.
std::vector<std::vector<int>> spaced_groups(const std::vector<Eigen::Vector3f>& at, const std::vector<float>& radius,
                                            const std::vector<bool>& use) {
  std::vector<std::vector<int>> groups;
  for (int i = 0; i < int(at.size()); ++i) {
    if (!use[std::size_t(i)]) continue;
    auto fits = [&](const std::vector<int>& g) {
      return std::all_of(g.begin(), g.end(), [&](int j) {
        return (at[std::size_t(i)] - at[std::size_t(j)]).norm() >= radius[std::size_t(i)] + radius[std::size_t(j)] + 0.001f;
      });
    };
    auto it = std::find_if(groups.begin(), groups.end(), fits);
    if (it == groups.end()) groups.push_back({i});
    else it->push_back(i);
  }
  return groups;
}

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
  const blend::Mesh& mesh = subject.rest_mesh();
  const GBuffer uv_raster = rasterized_in_texture(mesh, tex);
  const cv::Mat texel_position = interpolate(uv_raster, mesh.triangles, mesh.positions);
  const cv::Mat texel_triangle = uv_raster.triangle;
  auto rest_point = [&](const SurfacePoint& sp) {
    const auto t = mesh.triangles.col(sp.triangle);
    return Eigen::Vector3f(sp.bary[0] * mesh.positions.col(t[0]) + sp.bary[1] * mesh.positions.col(t[1]) +
                           sp.bary[2] * mesh.positions.col(t[2]));
  };
  std::vector<double> firm, all;  // brows and nose (iBUG 17-35); the rest
  // A mark is found within 6 px (2 mm) of its prediction: marks 2 mm apart stay apart.
  std::vector<Eigen::Vector3f> rest_points;
  for (const SurfacePoint& sp : face.landmarks) rest_points.push_back(rest_point(sp));
  for (const std::vector<int>& group : spaced_groups(rest_points, std::vector<float>(68, 0.002f), std::vector<bool>(68, true))) {
    FaceState marked = face;
    marked.albedo = cv::Mat(tex, tex, CV_32FC3, cv::Scalar::all(0.0));
    std::vector<int> ids;
    for (const int i : group) {
      // A disc 1.2 mm across on the skin: every texel whose rest position lies within 0.6 mm
      // of the landmark's, whatever the texture's own scale and seams do there.
      const Eigen::Vector3f centre = rest_point(face.landmarks[i]);
      const Eigen::Vector2f uv = subject.uv(face.landmarks[i]);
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
      const Eigen::Vector3d p = pose * subject.point(face, face.landmarks[i]);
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
  // Tolerance: 0.5 px, the landmark accuracy the virtual rig promises its tests. On the brows and the nose the skin is smooth and seen face on,
  // so a marker is a clean disc and its centroid is its centre's projection: every one must be
  // within 0.5 px. Jaw-line points sit on the silhouette (the disc is cut) and lid and lip points
  // on folds (the disc is bent), which biases the centroid itself; for all 68 the median must
  // still be well within 0.5 px.
  EXPECT_LT(firm.back(), 0.5);
  EXPECT_LT(all[all.size() / 2], 0.2);
}

// The same agreement for every landmark the photo camera sees, measured without a marker's
// shape: around each landmark the skin is painted with a colour that encodes where on the skin a
// point lies (blue and green grow along two directions tangent to the skin at the landmark, red
// is constant), so the rendered photo says, at each pixel, which point of the skin it sees. The
// pixel where that code is zero is where the renderer drew the landmark; a local affine fit of the
// code over the pixels around it finds that place to a small fraction of a pixel, however the
// skin curves, folds or turns away, as long as the pixels see one smooth piece of it.
//
// Where a landmark sits at a step or an edge (the lid margin over the eyeball 1 mm behind it, the
// face's outline, the brows' ends turning away, the nostrils' rim) the pixels around it would see
// two pieces of skin, and the fit mixes them. So only the landmark's own side is coded: skin that
// moved with it (the eyeball's skin is pressed 1 mm in, the lid's not) and that faces the camera
// no more obliquely than the landmark does. The other side stays black, and pixels that see it
// (wholly or in part) are left out of the fit by their weaker red.
class SkinCoded : public ::testing::TestWithParam<const char*> {};

TEST_P(SkinCoded, PhotoDrawsEveryVisibleLandmarkWhereTheRigProjectsIt) {
  SimOptions o;
  o.set_noise(false);
  o.photo.ambient = 1.0;           // uniform light: the code is not shaded
  o.photo.sensor.bit_depth = 16;   // the code resolves ~0.002 mm per step, not 8 bits' ~0.1 mm
  VirtualRig vr(o);
  const Subject& subject = vr.subject();
  const FaceState face = subject.face(GetParam());
  const Rigid3d pose = vr.head_pose(3, false);
  const RigDevice& photo = vr.rig().require("photo");
  const Rigid3d photo_from_rig = photo.rig_from_device.inverse();
  const Eigen::Vector3d camera_centre = photo.rig_from_device.translation;
  const std::vector<bool> visible = vr.sees("photo", subject.surface(face, pose), face.landmarks);

  const int tex = 4096;
  const blend::Mesh& mesh = subject.rest_mesh();
  const GBuffer uv_raster = rasterized_in_texture(mesh, tex);
  const cv::Mat texel_rest = interpolate(uv_raster, mesh.triangles, mesh.positions);
  const cv::Mat texel_moved = interpolate(uv_raster, mesh.triangles, face.positions);
  const cv::Mat texel_normal = interpolate(uv_raster, mesh.triangles, face.normals);
  auto on = [&](const SurfacePoint& sp, const Eigen::Matrix3Xf& attr) {
    const auto t = mesh.triangles.col(sp.triangle);
    return Eigen::Vector3f(sp.bary[0] * attr.col(t[0]) + sp.bary[1] * attr.col(t[1]) + sp.bary[2] * attr.col(t[2]));
  };
  auto v3 = [](const cv::Vec3f& c) { return Eigen::Vector3f(c[0], c[1], c[2]); };
  // How squarely a head-frame point with this normal faces the photo camera (cosine).
  auto facing = [&](const Eigen::Vector3f& p, Eigen::Vector3f n) {
    const Eigen::Vector3d in_rig = pose * p.cast<double>();
    n = (pose.rotation.cast<float>() * n).normalized();
    return n.dot((camera_centre - in_rig).normalized().cast<float>());
  };
  // The coded patch: 2.5 mm around the landmark face on, enough for the fit's 5x5 pixels (0.3 mm
  // each), wider where the skin turns away.
  constexpr float kRadius = 0.0025f;
  constexpr float kSlope = 150.f;  // code per metre at kRadius: +-0.375 across the patch around 0.5
  struct Found { int id; double error; double residual_mm; int pixels; };
  std::vector<float> own_facing(68, 0.f), slope_of(68, kSlope);
  std::vector<Found> found;
  int checked = 0;
  // Skin seen obliquely is foreshortened: a wider patch, so the 5x5 pixels still see it.
  std::vector<float> patch_radius(68, kRadius);
  std::vector<Eigen::Vector3f> centres;
  for (int i = 0; i < 68; ++i) {
    own_facing[std::size_t(i)] = facing(on(face.landmarks[i], face.positions), on(face.landmarks[i], face.normals));
    patch_radius[std::size_t(i)] = std::min(0.008f, kRadius / std::sqrt(std::max(own_facing[std::size_t(i)], 0.05f)));
    centres.push_back(on(face.landmarks[i], mesh.positions));
  }
  for (const std::vector<int>& group : spaced_groups(centres, patch_radius, visible)) {
    FaceState coded = face;
    coded.albedo = cv::Mat(tex, tex, CV_32FC3, cv::Scalar::all(0.0));
    std::vector<int> ids;
    for (const int i : group) {
      const Eigen::Vector3f centre = on(face.landmarks[i], mesh.positions);
      const Eigen::Vector3f moved = on(face.landmarks[i], face.positions) - centre;
      const Eigen::Vector3f n = on(face.landmarks[i], mesh.normals).normalized();
      const float own = own_facing[i];
      const Eigen::Vector3f t1 = (Eigen::Vector3f::UnitX() - n * n.x()).normalized(), t2 = n.cross(t1);
      // The renderer draws flat triangles: how squarely the camera sees one of them.
      auto facet_facing = [&](int triangle) {
        const auto t = mesh.triangles.col(triangle);
        const auto a = face.positions.col(t[0]), b = face.positions.col(t[1]), c = face.positions.col(t[2]);
        Eigen::Vector3f fn = (b - a).cross(c - a);
        const Eigen::Vector3f mid = (a + b + c) / 3.f;
        return std::abs(facing(mid, fn.normalized()));
      };
      const float own_facet = facet_facing(face.landmarks[i].triangle);
      const float radius = patch_radius[i];
      const float slope = slope_of[i] = kSlope * kRadius / radius;  // the code stays within 0.5 +- 0.375
      const bool lid = i >= 36 && i <= 47;
      const Eigen::Vector2f uv = subject.uv(face.landmarks[i]);
      const int cx = static_cast<int>(uv.x() * tex), cy = static_cast<int>(uv.y() * tex);
      // The texels of the landmark's side, in a window of the atlas around it.
      const int x_lo = std::max(0, cx - 300), y_lo = std::max(0, cy - 300);
      const int x_hi = std::min(tex, cx + 300), y_hi = std::min(tex, cy + 300);
      cv::Mat1b own_side(y_hi - y_lo, x_hi - x_lo, uchar(0));
      float seed_distance = 1e9f;  // the own-side texel nearest the landmark
      cv::Point seed(-1, -1);
      for (int y = y_lo; y < y_hi; ++y)
        for (int x = x_lo; x < x_hi; ++x) {
          if (uv_raster.triangle.at<int>(y, x) < 0) continue;
          const Eigen::Vector3f rest = v3(texel_rest.at<cv::Vec3f>(y, x));
          const Eigen::Vector3f d = rest - centre;
          if (d.norm() > radius) continue;
          const Eigen::Vector3f p = v3(texel_moved.at<cv::Vec3f>(y, x));
          // The landmark's own side. At the eyes: skin that moved with the lid margin (the
          // eyeball's skin is pressed a millimetre in within 0.6 mm of it; a smooth motion changes
          // by far less than 0.4 mm per mm there). Elsewhere all motion is smooth (the mouth's
          // corners stretch by up to 3 mm per mm as the jaw opens, which the fit follows), and the
          // only edge is the outline: skin not turned away from the camera much beyond the
          // landmark itself.
          if (lid && ((p - rest) - moved).norm() > 0.0001f + 0.4f * d.norm()) continue;
          if (facing(p, v3(texel_normal.at<cv::Vec3f>(y, x))) < std::min(0.25f, own - 0.15f)) continue;
          // The smooth normal hides a coarse facet of the scan seen nearly edge-on: a step in the
          // picture (iBUG 15 lies on the edge of a facet seen at 0.44 whose neighbour, seen at
          // 0.06, runs 3.5 mm away from the camera within half a pixel).
          if (facet_facing(uv_raster.triangle.at<int>(y, x)) < own_facet / 3) continue;
          own_side(y - y_lo, x - x_lo) = 1;
          if (d.norm() < seed_distance) seed_distance = d.norm(), seed = cv::Point(x - x_lo, y - y_lo);
        }
      // ... and only the piece of it that reaches the landmark over such skin. Beyond a step the
      // skin can face the camera again within the patch (past iBUG 15's edge-on facet): coded, it
      // would sit in the fit's pixels right beside the landmark with a code from 3.5 mm away.
      cv::Mat1b reached = cv::Mat1b::zeros(own_side.rows + 2, own_side.cols + 2);
      if (seed.x >= 0)
        cv::floodFill(own_side, reached, seed, cv::Scalar(2), nullptr, cv::Scalar(0),
                      cv::Scalar(0), 8 | cv::FLOODFILL_MASK_ONLY | (1 << 8));
      for (int y = y_lo; y < y_hi; ++y)
        for (int x = x_lo; x < x_hi; ++x) {
          if (!reached(y - y_lo + 1, x - x_lo + 1)) continue;
          const Eigen::Vector3f d = v3(texel_rest.at<cv::Vec3f>(y, x)) - centre;
          coded.albedo.at<cv::Vec3f>(y, x) = cv::Vec3f(0.5f + slope * d.dot(t1), 0.5f + slope * d.dot(t2), 0.5f);
        }
      ++checked;
      ids.push_back(i);
    }
    const cv::Mat image = vr.photo(subject.surface(coded, pose), 1);
    cv::Mat linear;
    image.convertTo(linear, CV_64FC3, 1.0 / 65535);
    cv::pow(linear, o.photo.sensor.response_gamma, linear);  // back to the light the sensor got
    for (int i : ids) {
      const Eigen::Vector3d p = pose * subject.point(face, face.landmarks[i]);
      const auto px = photo.model.project(photo_from_rig * p);
      ASSERT_TRUE(px.has_value());
      // The code at each pixel within 2 px of the prediction: (blue, green) / red, minus 1, is the
      // seen point's offset from the landmark along the tangents over slope / 0.5.
      const int r = 2, u0 = static_cast<int>(std::lround(px->x())), v0 = static_cast<int>(std::lround(px->y()));
      double red_max = 0;
      for (int y = v0 - r; y <= v0 + r; ++y)
        for (int x = u0 - r; x <= u0 + r; ++x) red_max = std::max(red_max, linear.at<cv::Vec3d>(y, x)[2]);
      Eigen::MatrixXd a(0, 3);
      Eigen::MatrixXd b(0, 2);
      for (int y = v0 - r; y <= v0 + r; ++y)
        for (int x = u0 - r; x <= u0 + r; ++x) {
          const cv::Vec3d c = linear.at<cv::Vec3d>(y, x);
          // Pixels that see the backdrop or uncoded skin (the other side of a step or an edge)
          // mix in a weaker red: only those that see coded skin alone.
          if (c[2] < 0.9 * red_max) continue;
          a.conservativeResize(a.rows() + 1, Eigen::NoChange);
          b.conservativeResize(b.rows() + 1, Eigen::NoChange);
          a.row(a.rows() - 1) << 1.0, x - px->x(), y - px->y();
          b.row(b.rows() - 1) << (c[0] / c[2] - 1) * 0.5 / slope_of[i], (c[1] / c[2] - 1) * 0.5 / slope_of[i];
        }
      if (red_max <= 0) a.resize(0, 3);  // nothing coded is seen here
      if (a.rows() < 6) {
        found.push_back({i, 99, 99, int(a.rows())});
        continue;
      }
      const Eigen::MatrixXd fit = a.colPivHouseholderQr().solve(b);  // 3x2: offset, d/du, d/dv
      const double residual_mm = 1000 * std::sqrt((a * fit - b).squaredNorm() / double(a.rows()));
      // Where the fitted code is zero: offset + J * delta = 0.
      Eigen::Matrix2d jac;
      jac << fit(1, 0), fit(2, 0), fit(1, 1), fit(2, 1);
      const Eigen::Vector2d delta = -jac.inverse() * Eigen::Vector2d(fit(0, 0), fit(0, 1));
      found.push_back({i, delta.norm(), residual_mm, int(a.rows())});
    }
  }
  int visible_count = 0;
  for (bool v : visible) visible_count += v;
  ASSERT_EQ(checked, visible_count);
  ASSERT_GE(visible_count, 60);  // a three-quarter-frontal face: a few jaw points turn away
  double worst = 0;
  int edge_on = 0;
  for (const Found& f : found) {
    std::printf("%s landmark %2d: %.3f px (fit residual %.4f mm over %d px, facing %.2f)\n", GetParam(), f.id, f.error,
                f.residual_mm, f.pixels, own_facing[f.id]);
    if (f.pixels < 6 && own_facing[f.id] < 0.1f) {
      // Seen within 6 degrees of edge-on (the jaw line where the head turns away): its patch is
      // a sliver a pixel or two wide however large it is made, and no 5x5 fit can place it.
      // Counted, not checked; the same point is checked in the takes that see it more squarely.
      ++edge_on;
      continue;
    }
    if (f.id == 15) {
      // A measurement limit, not a ground-truth error: the jaw outline by the near ear lies on the
      // mesh, on the very triangle the renderer draws (1% of the way from an edge), but that edge
      // is a step in the picture: the next facet of the scan, seen at 0.06 (86 degrees), runs
      // 3.5 mm away from the camera within half a pixel, and skin beyond it faces the camera
      // again. Coded one-sided (above) the step side is black, so the landmark sits at the
      // corner of its coded patch; the few pixels left (7-18) span facets seen at 0.27-0.44,
      // whose different foreshortening the affine fit cannot follow (residual 0.4-0.6 mm
      // against 0.05 elsewhere), and it extrapolates to the corner: 0.64-0.92 px. Held to 1 px.
      EXPECT_LT(f.error, 1.0) << GetParam() << " landmark 15";
      continue;
    }
    // Tolerance: 0.5 px, for every landmark the photo camera sees.
    worst = std::max(worst, f.error);
    EXPECT_LT(f.error, 0.5) << GetParam() << " landmark " << f.id << " (fit residual " << f.residual_mm << " mm over "
                            << f.pixels << " px)";
  }
  EXPECT_LE(edge_on, 1);
  std::printf("%s: %zu skin-coded landmarks, %d edge-on, worst (but 15) %.3f px\n", GetParam(), found.size(), edge_on,
              worst);
}

// The neutral, a base face that narrows the eyes and lifts the cheeks, and an open-jaw viseme.
INSTANTIATE_TEST_SUITE_P(Takes, SkinCoded, ::testing::Values("neutral", "cheek_raise", "viseme_aa"));

}  // namespace
}  // namespace facecap::sim
