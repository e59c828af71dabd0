#include "facecap/sim/virtual_rig.h"

#include <Eigen/Geometry>
#include <cstdlib>
#include <opencv2/imgproc.hpp>

#include "facecap/calib/board_render.h"
#include "facecap/core/error.h"
#include "facecap/sim/raster.h"
#include "seeds.h"

namespace facecap::sim {
namespace fs = std::filesystem;

namespace {

// The board print's softness, in texels (board_surface() says why).
constexpr double kBoardPrintBlurTexels = 1.0;

Eigen::Quaterniond euler_deg(double pitch, double yaw, double roll) {
  const double d = M_PI / 180;
  return Eigen::AngleAxisd(roll * d, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(yaw * d, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(pitch * d, Eigen::Vector3d::UnitX());
}

// A flat grid of (nx + 1) x (ny + 1) vertices, two triangles per cell, with uv (a, b) running
// 0..1 across it and each vertex at rig-frame point(a, b).
template <typename PointAt>
blend::Mesh grid_mesh(int nx, int ny, PointAt point) {
  blend::Mesh m;
  m.positions.resize(3, (nx + 1) * (ny + 1));
  m.uvs.resize(2, m.positions.cols());
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const double a = double(i) / nx, b = double(j) / ny;
      const int v = j * (nx + 1) + i;
      m.positions.col(v) = point(a, b).template cast<float>();
      m.uvs.col(v) << float(a), float(b);
    }
  m.triangles.resize(3, 2 * nx * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int v = j * (nx + 1) + i, t = 2 * (j * nx + i);
      m.triangles.col(t) << v, v + 1, v + nx + 2;
      m.triangles.col(t + 1) << v, v + nx + 2, v + nx + 1;
    }
  return m;
}

}  // namespace

SimOptions::SimOptions() {
  board.type = calib::BoardType::charuco_apriltag;
  board.squares_x = 9;
  board.squares_y = 7;
  board.square_size = 0.03;
  board.marker_size = 0.022;
  board.dictionary = "tag36h11";
}

bool SimOptions::IsValid(std::string* error) const {
  std::string why;
  if (!rig.IsValid(&why)) {
  } else if (!photo.sensor.IsValid(&why) || !scan.sensor.IsValid(&why)) {
  } else if (identity < 0) {
    why = "identity must be 0 or more";
  } else if (skin < 0 || skin > 6) {
    why = "skin type must be 0 (the scan's) or 1..6 (Fitzpatrick I..VI)";
  } else if (!(head_motion >= 0 && head_motion <= 10)) {
    why = "head motion must be 0..10";
  } else if (calibration_poses < 1 || calibration_poses > 200) {
    why = "calibration poses must be 1..200";
  } else if (const std::string b = board.validate(); !b.empty()) {
    why = "board: " + b;
  } else if (phase_steps != 0 && (phase_steps < 3 || phase_steps > 32)) {
    why = "phase steps must be 0 (none) or 3..32";
  } else if (phase_steps != 0 && phase_period < 2) {
    why = "phase period must be at least 2 projector pixels";
  } else if (phase_steps != 0 && (rig.projector_width % phase_period != 0 ||
                                  (phase_rows && rig.projector_height % phase_period != 0))) {
    why = "phase period " + std::to_string(phase_period) + " must divide the projector size " +
          std::to_string(rig.projector_width) + "x" + std::to_string(rig.projector_height);
  }
  if (error) *error = why;
  return why.empty();
}

void SimOptions::set_noise(bool on) { photo.sensor.noise = scan.sensor.noise = on; }

VirtualRig::VirtualRig(const SimOptions& options) : options_(options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(ErrorKind::usage, "sim options", why);
  rig_ = make_sim_rig(options.rig);
  photo_view_ = make_lens_view(rig_.require("photo").model, options.photo.optics.supersample);
  range_view_ = make_lens_view(rig_.require("range_camera").model, options.scan.optics.supersample);
  const CameraModel& projector = rig_.require("range_projector").model;
  if (options.phase_steps == 0) {
    sequence_ = structured_light::opencv_graycode_layout(projector.width(), projector.height());
  } else {
    structured_light::SequenceOptions so;
    so.width = projector.width();
    so.height = projector.height();
    so.phase_steps = options.phase_steps;
    so.phase_period = options.phase_period;
    so.phase_rows = options.phase_rows;
    sequence_ = structured_light::make_sequence(so);
  }
  for (int i = 0; i < sequence_.size(); ++i) patterns_.push_back(sequence_.render(i));
  // Board print: 0.2 mm texels, but never finer than about a rendered sub-pixel on the board at
  // the subject distance. The board is drawn by bilinear lookups in this texture, one per
  // sub-pixel, with no mipmaps: a texture minified under the sub-pixel grid aliases its edges,
  // which moved the corners of 640x512 renders by up to 0.1 px in a pattern that repeats with the
  // board's columns, the same in every seed, and pulled the solved principal point 1.5 px off.
  // A magnified texture keeps each edge's position (bilinear keeps the first moment of its ramp).
  const double fine_px_per_m = std::min(photo_view_.pinhole.fx, range_view_.pinhole.fx) / options.rig.subject_distance_m;
  board_ppm_ = std::min(5000.0, 100.0 * std::floor(0.8 * fine_px_per_m / 100.0));
  board_margin_px_ = static_cast<int>(std::lround(options.board.square_size * board_ppm_ * 0.5));
}

VirtualRig::~VirtualRig() = default;

const Subject& VirtualRig::subject() {
  if (!subject_) {
    SubjectOptions so = subject_files(options_.asset_dir);
    so.identity = options_.identity;
    so.skin = options_.skin;
    subject_ = std::make_unique<Subject>(so);
  }
  return *subject_;
}

cv::Mat VirtualRig::photo(const Surface& surface, std::uint64_t seed) {
  return render_photo(photo_view_, rig_.require("photo").rig_from_device, surface, options_.photo, seed);
}

ProjectedScan VirtualRig::projected_scan(const Surface& surface, double exposure) const {
  ScanOptions options = options_.scan;
  options.projector_gain *= exposure;  // the camera's exposure scales projector and room light alike
  options.ambient *= exposure;
  return ProjectedScan(range_view_, rig_.require("range_camera").rig_from_device, rig_.require("range_projector").model,
                       rig_.require("range_projector").rig_from_device, surface, options);
}

std::vector<cv::Mat> VirtualRig::scan(const Surface& surface, std::uint64_t seed, cv::Mat* true_depth, double exposure) {
  const ProjectedScan scan = projected_scan(surface, exposure);
  std::vector<cv::Mat> frames = scan.frames(patterns_, seed);
  if (true_depth) *true_depth = scan.true_depth().clone();
  return frames;
}

Surface VirtualRig::plane_surface() const {
  Surface s;
  const int n = 8;
  const Rigid3d rig_from_plane(euler_deg(8, -12, 0), Eigen::Vector3d(0, 0, options_.rig.subject_distance_m));
  s.mesh = grid_mesh(n, n, [&](double a, double b) { return rig_from_plane * Eigen::Vector3d((a - 0.5) * 0.5, (b - 0.5) * 0.4, 0); });
  s.mesh.normals = ((rig_from_plane.rotation * Eigen::Vector3d(0, 0, -1)).cast<float>()).replicate(1, s.mesh.vertex_count());
  s.albedo = cv::Mat(4, 4, CV_32FC3, cv::Scalar::all(0.7));  // matte light-grey card
  return s;
}

Surface VirtualRig::board_surface(const Rigid3d& rig_from_board, double flex_m) const {
  Surface s;
  if (board_texture_.empty()) {
    const cv::Mat print = calib::render_board(options_.board, board_ppm_, board_margin_px_);
    cv::Mat reflectance;
    print.convertTo(reflectance, CV_32F, (0.85 - 0.04) / 255.0, 0.04);  // matte black ink on white paper
    cv::cvtColor(reflectance, board_texture_, cv::COLOR_GRAY2BGR);
    // The renderer point-samples this texture (bilinear lookups at the pinhole's pixel centres),
    // so its edges must be band-limited first: a box-filtered edge under bilinear lookups is a
    // ramp a texel or two wide whose samples alias with the sub-pixel grid, and on boards square
    // to the image (edges along the pixel rows and columns, where the phase is the same all
    // along the edge) that moved the corners by 0.02-0.04 px (tests/sim/board_corner_truth_test.cpp).
    // A Gaussian of one texel (about 0.6 sensor px at the subject distance: a slightly soft
    // print, well inside a real lens's blur at f/8) brings those corners to ~0.005 px.
    cv::GaussianBlur(board_texture_, board_texture_, cv::Size(), kBoardPrintBlurTexels, kBoardPrintBlurTexels,
                     cv::BORDER_REPLICATE);
  }
  const double w = board_texture_.cols, h = board_texture_.rows;
  s.mesh = grid_mesh(24, 20, [&](double a, double b) {
    // Board frame: the texture's edges lie half a texel outside the first and last texel centres.
    const double x = (a * w - board_margin_px_) / board_ppm_, y = (b * h - board_margin_px_) / board_ppm_;
    const double bow = -flex_m * (1 - (2 * a - 1) * (2 * a - 1)) * (1 - (2 * b - 1) * (2 * b - 1));
    return rig_from_board * Eigen::Vector3d(x, y, bow);
  });
  blend::compute_normals(s.mesh.positions, s.mesh.triangles, &s.mesh.normals);
  s.albedo = board_texture_;
  return s;
}

std::vector<Rigid3d> VirtualRig::board_poses() const {
  // (x, y, z of the board centre in metres; pitch, yaw, roll in degrees): centre, the four
  // quadrants tilted towards the middle, near and far with strong tilt, turned left and right,
  // rolled. Far enough apart that every parameter is observed.
  // Stronger sets were tried at 640x512 (seeds 101-103, before the corner detector's saddle fit):
  // 30-40 deg tilts about both axes with boards reaching the photo's image corners, and nearer
  // (0.58-0.66 m) boards filling the corners. Neither moved the photo principal point's sigma
  // (0.5 px then) or the extrinsic z sigma (0.15 mm): both follow the solve's residual through
  // the narrow lenses' near-degeneracies (cx with p2 and cy with p1 correlate at 0.96 and 0.88;
  // z with focal length), not this table. The residual was 0.04 px, a fixed pattern of the
  // detector and render; with it down to 0.007 px the same 12 poses give sigmas of 0.15-0.2 px and
  // 0.06 mm, inside the calibration targets (docs/accuracy.md), so this table stays.
  struct P { double x, y, z, pitch, yaw, roll; };
  static const P table[] = {{0, 0, 0.70, 0, 0, 0},           {-0.05, -0.04, 0.68, 15, -20, 5},
                            {0.05, -0.04, 0.68, 15, 20, -5}, {-0.05, 0.04, 0.72, -15, -20, -5},
                            {0.05, 0.04, 0.72, -15, 20, 5},  {0, 0, 0.62, 25, 0, 0},
                            {0, 0, 0.80, -25, 0, 10},        {-0.03, 0, 0.66, 0, -30, 0},
                            {0.03, 0, 0.76, 0, 30, 0},       {0, -0.03, 0.70, -10, 10, 20},
                            {0, 0.03, 0.70, 10, -10, -20},   {0, 0, 0.64, 20, 20, 0}};
  const double scale = options_.rig.subject_distance_m / 0.7;
  const Eigen::Vector3d centre(options_.board.width_m() / 2, options_.board.height_m() / 2, 0);
  std::vector<Rigid3d> out;
  for (int i = 0; i < options_.calibration_poses; ++i) {
    const P& p = table[i % std::size(table)];
    const double jitter = i < int(std::size(table)) ? 0 : 3.0 * ((i * 7919) % 11 - 5) / 5.0;
    const Eigen::Quaterniond r = euler_deg(p.pitch + jitter, p.yaw - jitter, p.roll);
    const Eigen::Vector3d c(p.x * scale, p.y * scale, p.z * scale);
    out.emplace_back(r, c - r * centre);
  }
  return out;
}

Rigid3d VirtualRig::head_pose(int take, bool at_scan) const {
  cv::RNG rng(seed_for(options_.seed, kPose, static_cast<std::uint64_t>(take)));
  const double m = options_.head_motion;
  // Between takes a seated person shifts by a few millimetres and turns by a degree or two; in
  // the second between photo and scan, by a fraction of that.
  auto sway = [&](double deg, double metres) {
    return Rigid3d(euler_deg(rng.uniform(-deg, deg) * m, rng.uniform(-deg, deg) * m, rng.uniform(-deg, deg) * m * 0.5),
                   Eigen::Vector3d(rng.uniform(-metres, metres), rng.uniform(-metres, metres),
                                   rng.uniform(-metres, metres)) * m);
  };
  const Rigid3d take_sway = sway(2.0, 0.003);
  const Rigid3d scan_sway = sway(0.4, 0.0008);
  // Sway about the head's centre (~9 cm behind the nose tip), not about the nose.
  const Rigid3d head_centre(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, 0.09));
  Rigid3d pose = default_head_pose(options_.rig.subject_distance_m) * head_centre * take_sway * head_centre.inverse();
  if (at_scan) pose = pose * head_centre * scan_sway * head_centre.inverse();
  return pose;
}

std::vector<bool> VirtualRig::sees(const std::string& device, const Surface& surface,
                                   const std::vector<SurfacePoint>& points) const {
  const RigDevice& dev = rig_.require(device);
  const LensView& view = device == "photo" ? photo_view_ : range_view_;
  const Rigid3d device_from_rig = dev.rig_from_device.inverse();
  // A depth map at about sensor resolution through the view's pinhole (which covers the whole
  // field the lens sees); sub-pixel detail does not matter for who hides whom.
  const int ss = std::max(1, view.supersample);
  const Pinhole& fine = view.pinhole;
  const Pinhole coarse{fine.fx / ss, fine.fy / ss, (fine.cx + 0.5) / ss - 0.5, (fine.cy + 0.5) / ss - 0.5,
                       std::max(1, fine.width / ss), std::max(1, fine.height / ss)};
  const Eigen::Matrix3f r = device_from_rig.rotation.toRotationMatrix().cast<float>();
  const blend::Mesh& mesh = surface.mesh;
  const Eigen::Matrix3Xf in_device = to_frame(device_from_rig, mesh.positions);
  const GBuffer g = rasterize(in_device, mesh.triangles, coarse);
  std::vector<bool> out;
  for (const SurfacePoint& sp : points) {
    const auto tri = mesh.triangles.col(sp.triangle);
    Eigen::Vector3f p = Eigen::Vector3f::Zero(), n = Eigen::Vector3f::Zero();
    for (int k = 0; k < 3; ++k) p += sp.bary[k] * in_device.col(tri[k]), n += sp.bary[k] * (r * mesh.normals.col(tri[k]));
    const auto px = dev.model.project(p.cast<double>());
    bool seen = px && dev.model.in_image(*px) && p.z() > 0 && n.dot(-p) > 0;  // the camera is at the origin
    if (seen) {
      // Hidden when the surface in front along its ray is more than 2 mm nearer: well above the
      // depth step across one pixel of skin seen obliquely, well below a nose's or cheek's.
      const int x = cvRound(coarse.fx * p.x() / p.z() + coarse.cx), y = cvRound(coarse.fy * p.y() / p.z() + coarse.cy);
      float farthest_nearby = 0;  // the farthest surface among the 3x3 pixels around it
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int xx = std::clamp(x + dx, 0, coarse.width - 1), yy = std::clamp(y + dy, 0, coarse.height - 1);
          farthest_nearby = std::max(farthest_nearby, g.depth.at<float>(yy, xx));
        }
      seen = farthest_nearby > p.z() - 0.002f;
    }
    out.push_back(seen);
  }
  return out;
}

}  // namespace facecap::sim
