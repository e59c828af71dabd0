#include "facecap/sim/virtual_rig.h"

#include <Eigen/Geometry>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <mutex>
#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "facecap/blend/expressions.h"
#include "facecap/calib/board_render.h"
#include "facecap/capture/session.h"
#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "facecap/core/image_io.h"
#include "facecap/core/progress.h"
#include "facecap/structured_light/scan_frames.h"

namespace facecap::sim {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {
// Seed streams, so that no two images share their noise.
enum Stream : std::uint64_t { kPhoto = 1, kScan = 2, kPose = 3, kBoardPhoto = 4, kBoardScan = 5, kPlane = 6 };

// The board print's softness, in texels (board_surface() says why).
constexpr double kBoardPrintBlurTexels = 1.0;

std::uint64_t seed_for(std::uint64_t seed, Stream stream, std::uint64_t index) {
  return mix_seed(mix_seed(seed, stream), index);
}

Eigen::Quaterniond euler_deg(double pitch, double yaw, double roll) {
  const double d = M_PI / 180;
  return Eigen::AngleAxisd(roll * d, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(yaw * d, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(pitch * d, Eigen::Vector3d::UnitX());
}

std::string yaml_pose(const Rigid3d& rig_from_board) {
  cv::FileStorage fs_out(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  fs_out << "format" << "facecap-board-pose";
  fs_out << "version" << 1;
  cv::Mat m(4, 4, CV_64F);
  const Eigen::Matrix4d e = rig_from_board.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m.at<double>(r, c) = e(r, c);
  fs_out << "rig_from_board" << m;
  return fs_out.releaseAndGetString();
}

json point_json(const Eigen::Vector3d& p) { return json::array({p.x(), p.y(), p.z()}); }

json pixel_json(const CameraModel& model, const Rigid3d& device_from_rig, const Eigen::Vector3d& p) {
  const auto px = model.project(device_from_rig * p);
  if (!px || !model.in_image(*px)) return nullptr;
  return json::array({px->x(), px->y()});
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

std::string RecordingSummary::to_string() const {
  std::ostringstream out;
  out << kind << ": " << takes << " take(s), " << photos << " photo(s), " << scan_frames << " scan frame(s) in "
      << seconds << " s";
  return out.str();
}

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
    subject_ = std::make_unique<Subject>(subject_files(options_.asset_dir));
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
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double a = double(i) / n, b = double(j) / n;
      s.positions.push_back((rig_from_plane * Eigen::Vector3d((a - 0.5) * 0.5, (b - 0.5) * 0.4, 0)).cast<float>());
      s.normals.push_back((rig_from_plane.rotation * Eigen::Vector3d(0, 0, -1)).cast<float>());
      s.uvs.emplace_back(float(a), float(b));
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int v = j * (n + 1) + i;
      s.triangles.emplace_back(v, v + 1, v + n + 2);
      s.triangles.emplace_back(v, v + n + 2, v + n + 1);
    }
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
  const int nx = 24, ny = 20;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const double a = double(i) / nx, b = double(j) / ny;
      // Board frame: the texture's edges lie half a texel outside the first and last texel centres.
      const double x = (a * w - board_margin_px_) / board_ppm_, y = (b * h - board_margin_px_) / board_ppm_;
      const double bow = -flex_m * (1 - (2 * a - 1) * (2 * a - 1)) * (1 - (2 * b - 1) * (2 * b - 1));
      s.positions.push_back((rig_from_board * Eigen::Vector3d(x, y, bow)).cast<float>());
      s.uvs.emplace_back(float(a), float(b));
    }
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int v = j * (nx + 1) + i;
      s.triangles.emplace_back(v, v + 1, v + nx + 2);
      s.triangles.emplace_back(v, v + nx + 2, v + nx + 1);
    }
  TriMesh m;
  m.positions = s.positions;
  m.triangles = s.triangles;
  m.compute_normals();
  s.normals = m.normals;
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
  // 0.06 mm, inside the targets, so this table stays.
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

void write_surface_ply(const fs::path& path, const std::vector<Eigen::Vector3f>& pts,
                       const std::vector<Eigen::Vector3i>& tris) {
  std::ostringstream header;
  header << "ply\nformat binary_little_endian 1.0\ncomment facecap virtual rig ground truth, rig frame, metres\n"
         << "element vertex " << pts.size() << "\nproperty float x\nproperty float y\nproperty float z\n"
         << "element face " << tris.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  std::string bytes = header.str();
  const std::size_t start = bytes.size();
  bytes.resize(start + pts.size() * 12 + tris.size() * 13);
  char* p = bytes.data() + start;
  for (const auto& v : pts) {
    std::memcpy(p, v.data(), 12);  // x86-64 and aarch64 are little-endian
    p += 12;
  }
  for (const auto& t : tris) {
    *p++ = 3;
    std::memcpy(p, t.data(), 12);
    p += 12;
  }
  write_file_atomic(path, bytes);
}

RecordingSummary VirtualRig::record_scan(const fs::path& dir, ScanTarget target) {
  const auto t0 = std::chrono::steady_clock::now();
  Surface surface;
  if (target == ScanTarget::plane) {
    surface = plane_surface();
  } else {
    const Subject& s = subject();
    surface = s.surface(s.face("neutral"), head_pose(0, true));
  }
  cv::Mat depth;
  const auto frames = scan(surface, seed_for(options_.seed, kPlane, 0), &depth);
  structured_light::write_scan_frames(dir, sequence_, frames);
  write_rig_file(rig_, dir / "ground_truth" / "rig.yaml");
  write_image(dir / "ground_truth" / "depth.tiff", depth);
  RecordingSummary sum{"scan", 0, int(frames.size()), 0, 0};
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sum;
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
  const Eigen::Vector3f t = device_from_rig.translation.cast<float>();
  std::vector<Eigen::Vector3f> in_device(surface.positions.size());
  for (std::size_t i = 0; i < in_device.size(); ++i) in_device[i] = r * surface.positions[i] + t;
  const GBuffer g = rasterize(in_device, surface.triangles, coarse);
  std::vector<bool> out;
  for (const SurfacePoint& sp : points) {
    const Eigen::Vector3i& tri = surface.triangles[sp.triangle];
    Eigen::Vector3f p = Eigen::Vector3f::Zero(), n = Eigen::Vector3f::Zero();
    for (int k = 0; k < 3; ++k) p += sp.bary[k] * in_device[tri[k]], n += sp.bary[k] * (r * surface.normals[tri[k]]);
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

namespace {

// The range camera's exposure for the board, relative to the face's: the projector's white on
// white paper (0.85) would clip where skin (~0.45) does not, and clipped white squares moved the
// range camera's corners by ~0.1 px on the near poses, which tilted the solved range camera by
// 0.1 deg. An operator lowers the exposure for the board until its white frame does not clip;
// this keeps the nearest pose's white paper at ~0.9 of full scale.
constexpr double kBoardScanExposure = 0.45;

void record_calibration_into(VirtualRig& vr, const fs::path& dir, const fs::path& truth, std::uint64_t seed,
                             RecordingSummary& sum) {
  const auto poses = vr.board_poses();
  ensure_directory(dir);
  write_file_atomic(dir / "board.yaml", calib::format_board(vr.options().board));
  Progress progress("calibration poses", poses.size());
  std::vector<std::string> names(poses.size());
  std::vector<int> frame_counts(poses.size(), 0);
  auto record_pose = [&](std::size_t i) {
    char name[24];
    std::snprintf(name, sizeof name, "%03zu", i);
    // A real board bends a little when held by its edge: up to a millimetre at the centre.
    const double flex = 0.0005 * double((i * 37) % 3);
    const Surface board = vr.board_surface(poses[i], flex);
    write_image(dir / "poses" / name / "photo.png", vr.photo(board, seed_for(seed, kBoardPhoto, i)));
    const auto frames = vr.scan(board, seed_for(seed, kBoardScan, i), nullptr, kBoardScanExposure);
    structured_light::write_scan_frames(dir / "poses" / name / "range", vr.sequence(), frames);
    write_file_atomic(truth / "poses" / name / "board_pose.yaml", yaml_pose(poses[i]));
    names[i] = name;
    frame_counts[i] = int(frames.size());
    progress.step();
  };
  if (poses.size() < 2) {
    for (std::size_t i = 0; i < poses.size(); ++i) record_pose(i);  // each frame's passes in parallel
  } else {
    // Poses are independent (each has its own seeds), so two or more are rendered and written side
    // by side, each on one thread: that also overlaps one pose's PNG encoding and file syncs with
    // another's rendering, which parallelism inside a frame cannot. The nested parallel_for_ calls
    // run serially. The board's texture is made first: board_surface() caches it.
    vr.board_surface(poses.front(), 0.0);
    ensure_directory(dir / "poses");
    ensure_directory(truth / "poses");
    std::mutex failure_mutex;
    std::exception_ptr failure;
    cv::parallel_for_(
        cv::Range(0, int(poses.size())),
        [&](const cv::Range& r) {
          try {
            for (int i = r.start; i < r.end; ++i) record_pose(std::size_t(i));
          } catch (...) {  // parallel_for_ would turn it into a cv::Exception and lose its kind
            const std::lock_guard<std::mutex> lock(failure_mutex);
            if (!failure) failure = std::current_exception();
          }
        },
        double(poses.size()));
    if (failure) std::rethrow_exception(failure);
  }
  for (const int n : frame_counts) {
    sum.photos += 1;
    sum.scan_frames += n;
  }
  progress.done();
  const json manifest = {{"format", "facecap-calib-captures"}, {"version", 1}, {"board", "board.yaml"}, {"poses", json(names)}};
  write_file_atomic(dir / "manifest.json", manifest.dump(2) + "\n");
  write_rig_file(vr.rig(), truth / "rig.yaml");
}

}  // namespace

RecordingSummary VirtualRig::record_calibration(const fs::path& dir) {
  const auto t0 = std::chrono::steady_clock::now();
  RecordingSummary sum{"calibration", 0, 0, 0, 0};
  record_calibration_into(*this, dir, dir / "ground_truth", options_.seed, sum);
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sum;
}

RecordingSummary VirtualRig::record_session(const fs::path& dir) {
  const auto t0 = std::chrono::steady_clock::now();
  RecordingSummary sum{"session", 0, 0, 0, 0};
  const Subject& s = subject();
  const std::vector<std::string> plan = Subject::expressions();
  capture::SessionWriter writer(dir, "sim-subject-seed-" + std::to_string(options_.seed), plan);
  const fs::path truth = dir / "ground_truth";
  write_rig_file(rig_, truth / "rig.yaml");
  const RigDevice& photo_dev = rig_.require("photo");
  const RigDevice& range_dev = rig_.require("range_camera");
  const Rigid3d photo_from_rig = photo_dev.rig_from_device.inverse(), range_from_rig = range_dev.rig_from_device.inverse();
  const auto& coarse = s.coarse_triangles();
  int coarse_vertices = 0;
  for (const auto& t : coarse) coarse_vertices = std::max(coarse_vertices, t.maxCoeff() + 1);
  std::vector<Eigen::Vector3i> truth_triangles = coarse;
  for (const auto& t : s.mouth_mesh().triangles) truth_triangles.push_back(t + Eigen::Vector3i::Constant(coarse_vertices));
  Progress progress("session takes", plan.size());
  for (std::size_t i = 0; i < plan.size(); ++i) {
    const std::string& name = plan[i];
    if (writer.manifest().find(name)) {  // resuming: this take is already committed
      progress.step();
      continue;
    }
    const FaceState face = s.face(name);
    const Rigid3d at_photo = head_pose(int(i), false), at_scan = head_pose(int(i), true);
    const fs::path take = writer.take_dir(name);
    const Surface photo_surface = s.surface(face, at_photo);
    write_image(take / "photo.png", photo(photo_surface, seed_for(options_.seed, kPhoto, i)));
    const Surface scan_surface = s.surface(face, at_scan);
    const auto frames = scan(scan_surface, seed_for(options_.seed, kScan, i), nullptr);
    structured_light::write_scan_frames(take / "scan", sequence_, frames);
    writer.commit_take(name);

    // Ground truth: the surface at both instants, landmarks and wrinkles.
    const fs::path gt = truth / "takes" / name;
    // The skin one subdivision level up, and the mouth's inside (the Surface's last vertices).
    const std::size_t skin_vertices = s.rest_mesh().positions.size();
    auto truth_points = [&](const Surface& surface) {
      std::vector<Eigen::Vector3f> pts(surface.positions.begin(), surface.positions.begin() + coarse_vertices);
      pts.insert(pts.end(), surface.positions.begin() + long(skin_vertices), surface.positions.end());
      return pts;
    };
    write_surface_ply(gt / "surface.ply", truth_points(photo_surface), truth_triangles);
    write_surface_ply(gt / "surface_scan.ply", truth_points(scan_surface), truth_triangles);
    json lm = {{"format", "facecap-landmarks"}, {"version", 1}, {"scheme", "ibug68"}, {"frame", "rig"},
               {"photo", {{"points", json::array()}, {"pixels", json::array()}, {"visible", json::array()}}},
               {"scan", {{"points", json::array()}, {"range_pixels", json::array()}, {"visible", json::array()}}}};
    const std::vector<bool> photo_sees = sees("photo", photo_surface, face.landmarks);
    const std::vector<bool> range_sees = sees("range_camera", scan_surface, face.landmarks);
    for (std::size_t k = 0; k < face.landmarks.size(); ++k) {
      const Eigen::Vector3d head = s.point(face, face.landmarks[k]);
      const Eigen::Vector3d rp = at_photo * head, rs = at_scan * head;
      lm["photo"]["points"].push_back(point_json(rp));
      lm["photo"]["pixels"].push_back(pixel_json(photo_dev.model, photo_from_rig, rp));
      lm["photo"]["visible"].push_back(bool(photo_sees[k]));
      lm["scan"]["points"].push_back(point_json(rs));
      lm["scan"]["range_pixels"].push_back(pixel_json(range_dev.model, range_from_rig, rs));
      lm["scan"]["visible"].push_back(bool(range_sees[k]));
    }
    write_file_atomic(gt / "landmarks.json", lm.dump(1) + "\n");
    json wr = {{"format", "facecap-wrinkles"}, {"version", 1}, {"frame", "rig"}, {"expression", name},
               {"polylines", json::array()}};
    for (const WrinklePolyline& w : face.wrinkles) {
      json line = {{"region", w.region}, {"points", json::array()}, {"pixels", json::array()}};
      for (const SurfacePoint& p : w.points) {
        const Eigen::Vector3d rp = at_photo * s.point(face, p);
        line["points"].push_back(point_json(rp));
        line["pixels"].push_back(pixel_json(photo_dev.model, photo_from_rig, rp));
      }
      wr["polylines"].push_back(line);
    }
    write_file_atomic(gt / "wrinkles.json", wr.dump(1) + "\n");
    sum.takes += 1;
    sum.photos += 1;
    sum.scan_frames += int(frames.size());
    progress.step();
  }
  progress.done();
  if (!writer.manifest().calibration) {
    record_calibration_into(*this, dir / "calibration", truth / "calibration", mix_seed(options_.seed, 99), sum);
    writer.commit_calibration();
  }
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sum;
}

cv::Mat VirtualRig::contact_sheet(int tile_width) {
  const Subject& s = subject();
  const int tile_height = tile_width * 6 / 5;
  std::vector<cv::Mat> tiles;
  // The face fills the middle of the frame: a crop 0.23 x 0.28 of the image width around it.
  auto crop = [&](const cv::Mat& image, const std::string& label) {
    const int w = image.cols;
    const cv::Rect r(w / 2 - int(0.23 * w), image.rows / 2 - int(0.33 * w), int(0.46 * w), int(0.55 * w));
    cv::Mat tile;
    cv::Mat src = image(r & cv::Rect(0, 0, image.cols, image.rows));
    if (src.channels() == 1) cv::cvtColor(src, src, cv::COLOR_GRAY2BGR);
    cv::resize(src, tile, cv::Size(tile_width, tile_height), 0, 0, cv::INTER_AREA);
    cv::putText(tile, label, cv::Point(3, tile_height - 5), cv::FONT_HERSHEY_SIMPLEX, 0.32, cv::Scalar(255, 255, 255), 1,
                cv::LINE_AA);
    tiles.push_back(tile);
  };
  const auto names = Subject::expressions();
  for (std::size_t i = 0; i < names.size(); ++i) {
    const Surface surface = s.surface(s.face(names[i]), head_pose(int(i), false));
    crop(photo(surface, seed_for(options_.seed, kPhoto, i)), names[i]);
  }
  {
    const Surface surface = s.surface(s.face("neutral"), head_pose(0, true));
    const ProjectedScan scan = projected_scan(surface);
    const int frame = sequence_.find(structured_light::PatternKind::gray_column, 4, false);
    crop(scan.frame(patterns_[frame >= 0 ? frame : 0], 1), "gray column bit 4 (range cam)");
  }
  const int cols = 7;
  const int rows = (int(tiles.size()) + cols - 1) / cols;
  cv::Mat sheet(rows * tile_height, cols * tile_width, CV_8UC3, cv::Scalar(0, 0, 0));
  for (std::size_t i = 0; i < tiles.size(); ++i)
    tiles[i].copyTo(sheet(cv::Rect(int(i % cols) * tile_width, int(i / cols) * tile_height, tile_width, tile_height)));
  return sheet;
}

}  // namespace facecap::sim
