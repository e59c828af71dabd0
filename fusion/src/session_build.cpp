#include "facecap/fusion/session_build.h"

#include <chrono>
#include <functional>

#include "facecap/blend/expressions.h"
#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "facecap/core/image_io.h"
#include "facecap/core/parallel_tasks.h"
#include "facecap/core/progress.h"
#include "facecap/fusion/build_pictures.h"
#include "facecap/fusion/build_rig.h"
#include "facecap/fusion/face_box.h"
#include "facecap/fusion/rigid_areas.h"
#include "facecap/fusion/take_capture.h"
#include "facecap/fusion/take_landmarks.h"
#include "facecap/fusion/wireframe.h"
#include "facecap/session/session.h"
#include "facecap/session/session_layout.h"

namespace facecap::fusion {
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

// Times the stages into the report, one entry per stage in the order they ran.
class StageClock {
 public:
  explicit StageClock(BuildReport& report) : report_(report), start_(Clock::now()), stage_(start_) {}
  void finished(const std::string& stage) {
    const auto now = Clock::now();
    report_.stage_seconds.emplace_back(stage, std::chrono::duration<double>(now - stage_).count());
    stage_ = now;
  }
  double total() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  BuildReport& report_;
  Clock::time_point start_, stage_;
};

// The neutral first, then the plan's takes that have a counted attempt with a scan; the others
// (not captured, or photo-only: no depth to fit) are reported.
std::vector<std::string> takes_to_build(const session::Session& s, BuildReport& report) {
  if (!s.counted(std::string(blend::kNeutral)))
    throw Error(ErrorKind::inconsistent, "take neutral",
                "the session has no counted attempt of the neutral, which every other take is built against");
  std::vector<std::string> names{std::string(blend::kNeutral)};
  for (const session::TakeState& t : s.takes) {
    if (t.name == blend::kNeutral) continue;
    const session::PlanTake* planned = s.plan.find(t.name);
    const bool photo_only = planned && planned->captures == session::CaptureKind::photo;
    if (s.counted(t.name) && !photo_only) names.push_back(t.name);
    else report.skipped_takes.push_back(t.name);
  }
  return names;
}

FaceLandmarks find_landmarks(LandmarkDetector& detector, const session::Session& s, const std::string& take,
                             const cv::Mat& photo, const BuildOptions& options, TakeBuildFigures& figures) {
  const std::optional<TakeLandmarkFile> file = take_landmark_overrides(s, take, options.landmarks_dir);
  if (!file) return detector.detect(photo, "take " + take);
  figures.landmark_file = file->path.string();
  for (const auto& p : file->points) figures.operator_landmarks += p.has_value() ? 1 : 0;
  if (const auto all = all_from_operator(file->points)) return *all;
  return detector.detect(photo, "take " + take, file->points);
}

PhotoLandmarks photo_landmarks(const FaceLandmarks& found) {
  PhotoLandmarks out;
  for (int i = 0; i < 68; ++i) {
    out.pixels[i] = {found.points[i].x, found.points[i].y};
    out.valid[i] = true;
  }
  return out;
}

// The take's scan where its skin was at the photo's instant, in the photo camera's frame.
RangeSurface range_in_photo(const TakeCapture& take, const TakeRegistration& registration, const Rig& rig) {
  const RigDevice& photo = rig.require("photo");
  const Rigid3d photo_from_scan = photo.rig_from_device.inverse() * registration.photo_scan.photo_from_scan;
  const cv::Mat& xyz = take.scan.xyz;
  std::vector<Eigen::Vector3f> points;
  points.reserve(xyz.total());
  for (int y = 0; y < xyz.rows; ++y)
    for (int x = 0; x < xyz.cols; ++x) {
      const cv::Vec3f p = xyz.at<cv::Vec3f>(y, x);
      if (std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]))
        points.push_back((photo_from_scan * Eigen::Vector3d(p[0], p[1], p[2])).cast<float>());
    }
  Eigen::Matrix3Xf cloud(3, static_cast<Eigen::Index>(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) cloud.col(static_cast<Eigen::Index>(i)) = points[i];
  return RangeSurface::from_points(cloud, photo.model);
}

// A fit (the take's photo camera frame) in the model's frame: the rig frame in the neutral's pose.
Eigen::Matrix3Xf in_neutral_pose(const Eigen::Matrix3Xf& in_photo, const Rig& rig, const Rigid3d& neutral_from_take) {
  const Eigen::Matrix4f m = (neutral_from_take * rig.require("photo").rig_from_device).matrix().cast<float>();
  return (m.topLeftCorner<3, 3>() * in_photo).colwise() + m.topRightCorner<3, 1>();
}

// The motions' millimetres are how far they move the face's centre (`face_centre`, rig frame at the
// take's photo), not their translations, which a turn about the rig's origin would dominate.
void fill_registration_figures(const TakeRegistration& r, const Eigen::Vector3d& face_centre, TakeBuildFigures& f) {
  f.photo_scan_motion_deg = r.photo_scan.photo_from_scan.angle() * 180 / M_PI;
  f.photo_scan_motion_mm = 1e3 * (r.photo_scan.photo_from_scan.inverse() * face_centre - face_centre).norm();
  f.rigid_area_rms_mm = 1e3 * r.to_neutral.rms_m;
  f.rigid_area_inliers = r.take == blend::kNeutral ? 1.0 : r.to_neutral.inlier_share;
  f.neutral_from_take_deg = r.neutral_from_take.angle() * 180 / M_PI;
  f.neutral_from_take_mm = 1e3 * (r.neutral_from_take * face_centre - face_centre).norm();
  const Eigen::Matrix4d m = r.neutral_from_take.matrix();
  for (int i = 0; i < 16; ++i) f.neutral_from_take[i] = m(i / 4, i % 4);
  const cv::Mat& depth = r.depth.depth;
  f.depth_coverage = depth.empty() ? 0 : double(r.depth.covered) / double(depth.total());
}

void fill_texture_figures(const BakeSummary& s, TakeBuildFigures& f) {
  const double n = std::max(1.0, double(s.surface_texels));
  f.unseen_texture_share = double(s.surface_texels - s.seen) / n;
  f.unseen_by_reason = {s.back_facing / n, s.grazing / n, s.off_image / n, s.occluded / n};
}

// Where the wrinkle finder looks: skin the neutral's photo shows, outside the lids and the lips.
WrinkleFinderOptions wrinkle_options(const BuildOptions& options, const TextureBaker& baker, const BakedTexture& neutral) {
  WrinkleFinderOptions out = options.wrinkles;
  const cv::Mat& regions = baker.texel_regions();
  out.mask = cv::Mat::zeros(regions.size(), CV_8UC1);
  for (int y = 0; y < regions.rows; ++y)
    for (int x = 0; x < regions.cols; ++x) {
      const int r = regions.at<std::uint8_t>(y, x);
      const bool skin = r < kFaceRegionCount && r != int(FaceRegion::eye_left) && r != int(FaceRegion::eye_right) &&
                        r != int(FaceRegion::mouth);
      if (skin && neutral.state.at<std::uint8_t>(y, x) == std::uint8_t(TexelState::seen)) out.mask.at<std::uint8_t>(y, x) = 255;
    }
  out.area_name = [regions](const cv::Point2f& p) {
    const int x = std::clamp(int(std::lround(p.x)), 0, regions.cols - 1), y = std::clamp(int(std::lround(p.y)), 0, regions.rows - 1);
    const int r = regions.at<std::uint8_t>(y, x);
    return r < kFaceRegionCount ? std::string(to_string(FaceRegion(r))) : std::string("wrinkle");
  };
  return out;
}

// Runs `work(i)` for the takes first..last-1 side by side (core/parallel_tasks.h; a nested
// parallel_for_ inside runs serially, so the cores are not oversubscribed); the first failure in
// take order is rethrown once all have ended, so the error does not depend on the timing.
void for_each_take(std::size_t first, std::size_t last, const std::function<void(std::size_t)>& work) {
  if (first >= last) return;
  rethrow_first(run_tasks_in_parallel(int(last - first), [&](int k) { work(first + std::size_t(k)); }));
}

// The stages over all takes; `built` gathers what each take gives.
class SessionBuild {
 public:
  SessionBuild(const fs::path& dir, const BuildOptions& options)
      : options_(options), session_(session::read_session(dir)), clock_(out_.report) {}

  BuiltModel run() {
    start_report();
    BuildRig rig = rig_for_build(session_, options_.rig_file);
    out_.rig = rig.rig;
    record_rig(rig);
    clock_.finished("rig");
    names_ = takes_to_build(session_, out_.report);
    Progress progress("build", names_.size() * 4 + 2);
    read_and_find_landmarks(progress);
    register_takes(progress);
    fit_takes(progress);
    bake_textures(progress);
    assemble_model();
    progress.step();
    find_wrinkles();
    progress.step();
    out_.report.seconds = clock_.total();
    return std::move(out_);
  }

 private:
  void start_report() {
    BuildReport& r = out_.report;
    r.session = session_.dir.string();
    r.subject = session_.manifest.subject;
    r.session_manifest_sha256 = session::sha256_hex(read_file(session_.dir / session::kManifestFile, 1u << 20));
    r.facecap_version = options_.facecap_version;
    r.options = options_.to_json();
  }

  void record_rig(const BuildRig& rig) {
    out_.report.rig_source = rig.source;
    out_.report.rig_path = rig.path;
    out_.report.rig_sha256 = rig.sha256;
    out_.report.rig_calibration_rms_px = rig.calibration_rms_px;
  }

  // The takes are read side by side (PNG decoding is most of it); the detector runs on one thread.
  void read_and_find_landmarks(Progress& progress) {
    captures_.resize(names_.size());
    for_each_take(0, names_.size(), [&](std::size_t i) {
      captures_[i] = read_take(session_.photo_path(names_[i]).parent_path(), names_[i], out_.rig);
    });
    clock_.finished("read");
    LandmarkDetector detector = LandmarkDetector::load_default();
    for (std::size_t i = 0; i < names_.size(); ++i) {
      BuiltTake take;
      take.name = names_[i];
      take.photo = bgr8(captures_[i].photo);
      TakeBuildFigures figures;
      figures.take = names_[i];
      figures.attempt = session_.counted(names_[i])->number;
      take.landmarks = find_landmarks(detector, session_, names_[i], captures_[i].photo, options_, figures);
      out_.takes.push_back(std::move(take));
      out_.report.takes.push_back(std::move(figures));
      progress.step();
    }
    clock_.finished("landmarks");
  }

  void register_takes(Progress& progress) {
    const cv::Size size = captures_[0].photo.size();
    const cv::Mat neutral_mask = rigid_area_mask(out_.takes[0].landmarks.points, size);
    out_.takes[0].registration = register_neutral(captures_[0], out_.rig, options_.registration);
    progress.step();
    for_each_take(1, names_.size(), [&](std::size_t i) {
      const cv::Mat mask = rigid_area_mask(out_.takes[i].landmarks.points, size);
      out_.takes[i].registration = register_take(captures_[i], mask, captures_[0], out_.takes[0].registration, neutral_mask,
                                                 out_.rig, options_.registration);
      progress.step();
    });
    clock_.finished("register");
  }

  void fit_takes(Progress& progress) {
    fit_take(0, options_.fitting);
    progress.step();
    // Two takes fit side by side with a thread each use the cores better than one with two: much
    // of a fit (the scan's re-sampling, the flow) runs on one thread.
    FitOptions side_by_side = options_.fitting;
    side_by_side.threads = 1;
    for_each_take(1, names_.size(), [&](std::size_t i) {
      fit_take(i, side_by_side);
      progress.step();
    });
    captures_.clear();  // the scans are in the fits now; a full session's would fill memory
    clock_.finished("fit");
  }

  void fit_take(std::size_t i, const FitOptions& fit_options) {
    BuiltTake& take = out_.takes[i];
    const RangeSurface range = range_in_photo(captures_[i], take.registration, out_.rig);
    FitInputs inputs;
    inputs.photo = take.photo;
    inputs.camera = out_.rig.require("photo").model;
    inputs.landmarks = photo_landmarks(take.landmarks);
    inputs.range = &range;
    if (i > 0) {
      inputs.neutral = &out_.takes[0].fit;
      inputs.neutral_photo = out_.takes[0].photo;
    }
    take.fit = fit_wireframe(wireframe_, inputs, fit_options);
    TakeBuildFigures& f = out_.report.takes[i];
    f.landmark_residual_px = take.fit.summary.landmark_rms_px;
    f.scan_residual_mm = take.fit.summary.scan_rms_mm;
    f.scan_vertices = take.fit.summary.scan_vertices;
    const Eigen::Vector3d in_photo = take.fit.mesh.positions.rowwise().mean().cast<double>();
    const Eigen::Vector3d centre = out_.rig.require("photo").rig_from_device * in_photo;
    fill_registration_figures(take.registration, centre, f);
  }

  void bake_textures(Progress& progress) {
    baker_.emplace(wireframe_, options_.texture);
    const CameraModel& camera = out_.rig.require("photo").model;
    auto bake = [&](std::size_t i) {
      BuiltTake& take = out_.takes[i];
      take.texture = baker_->bake(take.fit.mesh.positions, take.photo, camera, i == 0 ? nullptr : &out_.takes[0].texture);
      fill_texture_figures(take.texture.summary, out_.report.takes[i]);
      progress.step();
    };
    bake(0);
    for_each_take(1, names_.size(), bake);
    clock_.finished("texture");
  }

  void assemble_model() {
    blend::Model& model = out_.model;
    std::vector<Eigen::Matrix3Xf> positions;
    for (const BuiltTake& take : out_.takes)
      positions.push_back(in_neutral_pose(take.fit.mesh.positions, out_.rig, take.registration.neutral_from_take));
    model.topology = wireframe_.mesh;
    model.topology.positions = positions[0];
    model.neutral = blend::make_face(std::string(blend::kNeutral), positions[0], out_.takes[0].texture.texture);
    for (std::size_t i = 1; i < out_.takes.size(); ++i)
      model.targets.push_back(blend::make_face(out_.takes[i].name, positions[i], out_.takes[i].texture.texture));
    const std::vector<Eigen::Matrix3Xf> targets(positions.begin() + 1, positions.end());
    const RigDevice& photo = out_.rig.require("photo");
    model.parts = make_eyes_and_mouth(wireframe_, positions[0], targets, out_.takes[0].photo, photo.model,
                                      photo.rig_from_device.inverse(), options_.parts);
    model.subject = session_.manifest.subject;
    model.landmarks = blend::ModelLandmarks{"ibug68", std::vector<int>(wireframe_.ibug68.begin(), wireframe_.ibug68.end())};
    clock_.finished("parts");
  }

  void find_wrinkles() {
    std::vector<std::pair<std::string, cv::Mat>> base_faces;
    for (const blend::Face& f : out_.model.targets)
      if (f.kind == blend::TargetKind::base) base_faces.emplace_back(f.name, f.texture);
    const WrinkleFinding found = find_wrinkle_regions(out_.model.neutral.texture, base_faces,
                                                      wrinkle_options(options_, *baker_, out_.takes[0].texture));
    out_.model.wrinkles = found.wrinkles;
    out_.report.wrinkle_regions = static_cast<int>(found.wrinkles.regions.size());
    clock_.finished("wrinkles");
    out_.model.provenance = out_.report.provenance();
  }

  const BuildOptions& options_;
  session::Session session_;
  BuiltModel out_;
  StageClock clock_;
  StandardWireframe wireframe_ = load_standard_wireframe();
  std::vector<std::string> names_;
  std::vector<TakeCapture> captures_;  // per take, until the fits have used the scans
  std::optional<TextureBaker> baker_;
};

}  // namespace

bool BuildOptions::IsValid(std::string* error) const {
  std::string why;
  if (!registration.IsValid(&why)) why = "registration: " + why;
  else if (!fitting.IsValid(&why)) why = "fitting: " + why;
  else if (!texture.IsValid(&why)) why = "texture: " + why;
  else if (!parts.IsValid(&why)) why = "parts: " + why;
  else if (const std::string w = wrinkles.validate(); !w.empty()) why = "wrinkles: " + w;
  if (error) *error = why;
  return why.empty();
}

nlohmann::json BuildOptions::to_json() const {
  return {{"rig", rig_file ? rig_file->string() : std::string("session calibration")},
          {"landmarks_dir", landmarks_dir ? landmarks_dir->string() : std::string()},
          {"texture_size", texture.texture_size},
          {"fit_rounds", fitting.rounds},
          {"max_wrinkle_regions", wrinkles.max_regions}};
}

BuiltModel build_session_model(const fs::path& session_dir, const BuildOptions& options) {
  if (std::string why; !options.IsValid(&why)) throw Error(ErrorKind::usage, "build options", why);
  return SessionBuild(session_dir, options).run();
}

void write_built_model(const BuiltModel& built, const fs::path& out_dir) {
  blend::write_model_dir(built.model, out_dir);
  write_rig_file(built.rig, out_dir / "rig.yaml");
  write_file_atomic(out_dir / "build.json", built.report.to_json().dump(1) + "\n");
}

void write_debug_pictures(const BuiltModel& built, const fs::path& debug_dir) {
  ensure_directory(debug_dir);
  const CameraModel& camera = built.rig.require("photo").model;
  std::vector<std::string> names;
  std::vector<cv::Mat> textures, states;
  for (const BuiltTake& take : built.takes) {
    std::vector<bool> from_operator;
    for (LandmarkSource s : take.landmarks.sources) from_operator.push_back(s == LandmarkSource::operator_file);
    write_image(debug_dir / (take.name + "_fit.png"),
                draw_fit_over_photo(take.photo, take.landmarks.points, from_operator, take.fit.mesh, camera));
    write_image(debug_dir / (take.name + "_depth.png"),
                draw_registered_depth(take.registration.depth.depth, take.registration.depth.filled));
    names.push_back(take.name);
    textures.push_back(take.texture.texture);
    states.push_back(take.texture.state);
  }
  write_image(debug_dir / "textures.png", draw_textures_side_by_side(names, textures, states));
}

}  // namespace facecap::fusion
