// The wireframe fitting (fusion/fitting.h) on the virtual rig at 640x512, graded against the
// ground truth the rig knows in-process (the true surfaces, their one topology, the true 3D
// landmarks). Targets at 1280x1024 (docs/accuracy.md, "Wireframe fitting"): surface RMS 0.5 mm,
// correspondence RMS 1.0 mm, inner landmarks 2.5 mm RMS. At 640x512 a photo pixel spans twice the
// skin (0.58 mm at 0.7 m with the 1200 px focal length), so the correspondence, which rests on the
// optical flow's pixels, is allowed twice the millimetres; the surface and landmark targets are
// kept. (At 1280x1024 the open mouth misses the correspondence target: docs/accuracy.md.)
//
// Inputs: landmark pixels are the true ones in every test here (the detector is a separate part).
// The UpperBound tests take the true surface, rasterised into the photo camera, as the range
// surface; the RealScan tests take the take's real range scan, decoded and triangulated by
// structured_light from the range camera's frames and moved into the photo camera's frame by the
// rig's extrinsics (the true rig file here, as the session's calibration would give it within the
// calibration targets of docs/accuracy.md), ignoring the head's small sway between photo and scan (up to 0.4 degrees and
// 0.8 mm), which the registration would remove.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <map>
#include <memory>

#include "facecap/fusion/fitting.h"
#include "facecap/fusion/initial_warp.h"
#include "facecap/sim/virtual_rig.h"
#include "facecap/structured_light/scanner.h"
#include "mesh_closest_point.h"

namespace facecap::fusion {
namespace {

using test::MeshClosestPoint;

// The takes: the neutral, a base face that moves the forehead's skin, one that opens the mouth.
const std::vector<std::string> kTakes = {"neutral", "brow_raise", "viseme_aa"};

struct Take {
  std::string name;
  sim::Surface surface;       // at the photo's instant, rig frame
  sim::Surface scan_surface;  // at the scan's instant
  cv::Mat photo;
  PhotoLandmarks landmarks;                 // true pixels, valid where the photo sees the point
  std::array<Eigen::Vector3d, 68> points;  // true 3D landmarks, photo camera frame
  std::unique_ptr<MeshClosestPoint> truth;  // of `surface` in the photo camera frame
  Eigen::Matrix3Xf truth_positions;         // `surface` in the photo camera frame
};

struct Scene {
  std::unique_ptr<sim::VirtualRig> rig;
  StandardWireframe wireframe;
  CameraModel camera;
  Rigid3d photo_from_rig;
  std::vector<Take> takes;
};

// The photo's width: 640 in the suite; FACECAP_FITTING_TEST_WIDTH=1280 runs the same checks at
// 1280x1024 by hand (the figures in docs/accuracy.md), with the tolerances that size allows.
int photo_width() {
  const char* width = std::getenv("FACECAP_FITTING_TEST_WIDTH");
  return width && std::string(width) == "1280" ? 1280 : 640;
}
// The correspondence target (1.0 mm at 1280x1024) scaled with the skin a photo pixel spans.
double correspondence_target_mm() { return 1.0 * 1280.0 / photo_width(); }

Scene& scene() {
  static Scene* s = [] {
    auto* out = new Scene;
    sim::SimOptions options;
    options.rig.set_camera_size(photo_width(), photo_width() * 4 / 5);
    options.phase_steps = 8;  // the scanner's own sequence (structured_light/scanner.h)
    out->rig = std::make_unique<sim::VirtualRig>(options);
    out->wireframe = load_standard_wireframe();
    const RigDevice& photo = out->rig->rig().require("photo");
    out->camera = photo.model;
    out->photo_from_rig = photo.rig_from_device.inverse();
    const sim::Subject& subject = out->rig->subject();
    for (std::size_t i = 0; i < kTakes.size(); ++i) {
      Take t;
      t.name = kTakes[i];
      const sim::FaceState face = subject.face(t.name);
      const Rigid3d at_photo = out->rig->head_pose(static_cast<int>(i), false);
      t.surface = subject.surface(face, at_photo);
      t.scan_surface = subject.surface(face, out->rig->head_pose(static_cast<int>(i), true));
      t.photo = out->rig->photo(t.surface, 100 + i);
      const std::vector<bool> seen = out->rig->sees("photo", t.surface, face.landmarks);
      for (int l = 0; l < 68; ++l) {
        t.points[l] = out->photo_from_rig * (at_photo * subject.point(face, face.landmarks[l]));
        const auto pixel = out->camera.project(t.points[l]);
        t.landmarks.valid[l] = seen[l] && pixel.has_value();
        if (pixel) t.landmarks.pixels[l] = *pixel;
      }
      t.truth_positions.resize(3, t.surface.mesh.vertex_count());
      for (int v = 0; v < t.surface.mesh.vertex_count(); ++v)
        t.truth_positions.col(v) = (out->photo_from_rig * t.surface.mesh.positions.col(v).cast<double>()).cast<float>();
      t.truth = std::make_unique<MeshClosestPoint>(t.truth_positions, t.surface.mesh.triangles);
      out->takes.push_back(std::move(t));
    }
    return out;
  }();
  return *s;
}

// The true surface as a perfect range finder in the photo camera's place would see it.
RangeSurface true_range_surface(const Take& take) {
  Scene& s = scene();
  const Rig& rig = s.rig->rig();
  const sim::ProjectedScan view(s.rig->photo_view(), rig.require("photo").rig_from_device, rig.require("range_projector").model,
                                rig.require("range_projector").rig_from_device, take.surface, s.rig->options().scan);
  return RangeSurface::from_depth(view.true_depth(), s.camera);
}

// The take's real scan: the range camera's frames decoded and triangulated, in the photo's frame.
RangeSurface measured_range_surface(const Take& take, int index) {
  Scene& s = scene();
  structured_light::ScanFrames frames;
  frames.sequence = s.rig->sequence();
  frames.images = s.rig->scan(take.scan_surface, 500 + index, nullptr);
  const auto processed = structured_light::process_scan(frames, s.rig->rig(), structured_light::ScannerProfile{}, take.name);
  const cv::Mat& xyz = processed.range.xyz;
  std::vector<Eigen::Vector3f> points;
  for (int y = 0; y < xyz.rows; ++y)
    for (int x = 0; x < xyz.cols; ++x) {
      const cv::Vec3f p = xyz.at<cv::Vec3f>(y, x);
      if (std::isfinite(p[0]) && std::isfinite(p[2])) points.push_back((s.photo_from_rig * Eigen::Vector3d(p[0], p[1], p[2])).cast<float>());
    }
  Eigen::Matrix3Xf cloud(3, static_cast<Eigen::Index>(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) cloud.col(static_cast<Eigen::Index>(i)) = points[i];
  return RangeSurface::from_points(cloud, s.camera);
}

struct Grades {
  double surface_rms_mm = 0;
  double scan_vertices_rms_mm = 0;          // over the vertices on the scan only
  double interpolated_vertices_rms_mm = 0;  // over the others
  double landmark_rms_mm = 0;
  int landmarks = 0;
};

Grades grade(const Take& take, const FitResult& fit) {
  const Scene& s = scene();
  Grades g;
  double sum[2] = {0, 0};
  int count[2] = {0, 0};
  const int n = fit.mesh.vertex_count();
  for (int v = 0; v < n; ++v) {
    const int k = fit.sources[v] == VertexSource::scan ? 0 : 1;
    sum[k] += std::pow(take.truth->closest(fit.mesh.positions.col(v).cast<double>(), 4).distance, 2);
    ++count[k];
  }
  g.surface_rms_mm = 1e3 * std::sqrt((sum[0] + sum[1]) / n);
  g.scan_vertices_rms_mm = 1e3 * std::sqrt(sum[0] / std::max(1, count[0]));
  g.interpolated_vertices_rms_mm = 1e3 * std::sqrt(sum[1] / std::max(1, count[1]));
  double lsum = 0;
  for (int l = 17; l < 68; ++l) {
    if (!take.landmarks.valid[l]) continue;
    lsum += (fit.mesh.positions.col(s.wireframe.ibug68[l]).cast<double>() - take.points[l]).squaredNorm();
    ++g.landmarks;
  }
  g.landmark_rms_mm = 1e3 * std::sqrt(lsum / std::max(1, g.landmarks));
  return g;
}

// Vertex i's material point on the true neutral (its closest point there), carried to the take's
// true surface through the shared topology, against the take's fitted vertex i; over the vertices
// on the scan in both takes whose neutral vertex lies within 1 mm of the true neutral.
double correspondence_rms_mm(const Take& neutral, const FitResult& neutral_fit, const Take& take, const FitResult& fit) {
  double sum = 0;
  int n = 0;
  for (int v = 0; v < fit.mesh.vertex_count(); ++v) {
    if (neutral_fit.sources[v] != VertexSource::scan || fit.sources[v] != VertexSource::scan) continue;
    const auto c = neutral.truth->closest(neutral_fit.mesh.positions.col(v).cast<double>());
    if (c.triangle < 0 || c.distance > 0.001) continue;
    const Eigen::Vector3d material = MeshClosestPoint::point_on(take.truth_positions, take.surface.mesh.triangles, c.triangle, c.bary);
    sum += (fit.mesh.positions.col(v).cast<double>() - material).squaredNorm();
    ++n;
  }
  EXPECT_GT(n, 3000) << take.name << ": too few vertices graded";
  return 1e3 * std::sqrt(sum / std::max(1, n));
}

FitResult fit_take(const Take& take, const RangeSurface& range, const FitResult* neutral) {
  const Scene& s = scene();
  FitInputs in;
  in.photo = take.photo;
  in.camera = s.camera;
  in.landmarks = take.landmarks;
  in.range = &range;
  if (neutral) {
    in.neutral = neutral;
    in.neutral_photo = s.takes[0].photo;
  }
  FitResult fit = fit_wireframe(s.wireframe, in);
  std::cout << take.name << ":\n" << fit.summary.report();
  return fit;
}

// Fits every take (neutral first) with the range surfaces `range_of` gives, and grades them.
void fit_and_grade(const std::function<RangeSurface(const Take&, int)>& range_of, double surface_mm, double correspondence_mm,
                   double landmark_mm) {
  Scene& s = scene();
  std::vector<FitResult> fits;
  for (std::size_t i = 0; i < s.takes.size(); ++i) {
    const RangeSurface range = range_of(s.takes[i], static_cast<int>(i));
    fits.push_back(fit_take(s.takes[i], range, i == 0 ? nullptr : &fits[0]));
    const Grades g = grade(s.takes[i], fits.back());
    std::cout << "  graded: surface RMS " << g.surface_rms_mm << " mm (on the scan " << g.scan_vertices_rms_mm
              << ", interpolated " << g.interpolated_vertices_rms_mm << "), inner landmarks " << g.landmark_rms_mm << " mm RMS ("
              << g.landmarks << ")\n";
    EXPECT_LE(g.surface_rms_mm, surface_mm) << s.takes[i].name;
    EXPECT_LE(g.landmark_rms_mm, landmark_mm) << s.takes[i].name;
    EXPECT_GE(g.landmarks, 40) << s.takes[i].name;
    if (i == 0) continue;
    const double c = correspondence_rms_mm(s.takes[0], fits[0], s.takes[i], fits[i]);
    std::cout << "  graded: correspondence RMS " << c << " mm\n";
    EXPECT_LE(c, correspondence_mm) << s.takes[i].name;
    EXPECT_GT(fits[i].summary.flow_vertices, 2000) << s.takes[i].name;
  }
}

TEST(FittingUpperBound, TrueLandmarksAndTrueSurface) {
  // Tolerances: the surface and landmark targets as they are, the correspondence target doubled
  // for 640x512 (top of the file). Measured (neutral, brow_raise, viseme_aa): surface RMS 0.27,
  // 0.28, 0.20 mm; correspondence 0.42, 1.42 mm; inner landmarks 0.49, 0.55, 0.71 mm.
  fit_and_grade([](const Take& t, int) { return true_range_surface(t); }, 0.5, correspondence_target_mm(), 2.5);
}

TEST(FittingRealScanTrueRigAndLandmarks, MeasuredScans) {
  // The measured scans add the range finder's noise (0.3 mm RMS at 1280x1024, more at 640x512) and
  // the photo-scan sway the registration would remove (up to 0.8 mm at the face), which also sets
  // the scan against the photo's landmarks and flow: the surface and correspondence tolerances get
  // 0.3 and 0.5 mm more than the UpperBound's for it; landmarks as there. Measured (neutral,
  // brow_raise, viseme_aa): surface RMS 0.67, 0.66, 0.60 mm; correspondence 0.89, 1.79 mm; inner
  // landmarks 1.49, 1.30, 1.53 mm.
  fit_and_grade([](const Take& t, int i) { return measured_range_surface(t, i); }, 0.8, correspondence_target_mm() + 0.5, 2.5);
}

TEST(FittingInitialWarpUpperBound, PutsLandmarkVerticesOnTheirPixels) {
  // The thin-plate spline interpolates the landmarks, so each valid landmark's vertex starts on
  // its ray: within 0.05 px (the depth lookup moves it along the ray only, and the point map's
  // bilinear interpolation by a hundredth of a pixel).
  Scene& s = scene();
  const Take& take = s.takes[0];
  const RangeSurface range = true_range_surface(take);
  const InitialWarp warp = initial_warp(s.wireframe, take.landmarks, range, 0.02, 0.01);
  int checked = 0;
  for (int l = 17; l < 68; ++l) {
    if (!take.landmarks.valid[l] || warp.sources[s.wireframe.ibug68[l]] != VertexSource::scan) continue;
    const auto p = s.camera.project(warp.positions.col(s.wireframe.ibug68[l]));
    ASSERT_TRUE(p);
    EXPECT_LT((*p - take.landmarks.pixels[l]).norm(), 0.05) << "landmark " << l + 1;
    ++checked;
  }
  EXPECT_GT(checked, 40);
  // Metres on the face per template metre: the subject's face is about the template's size.
  EXPECT_GT(warp.template_scale, 0.7);
  EXPECT_LT(warp.template_scale, 1.4);
}

}  // namespace
}  // namespace facecap::fusion
