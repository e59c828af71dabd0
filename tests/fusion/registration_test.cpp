// Photo-range registration (fusion/registration.h) on one small session of the virtual rig:
// 320x256, the neutral and three base faces (the nose wrinkling, the brows raised, the mouth open
// wide: the expressions that move the rigid areas' surroundings most), the rig solved from the
// session's own calibration captures by `facecap calib rig`. The head sways as the virtual
// subject's does (+-2 deg and 3 mm per take, +-0.4 deg and 0.8 mm between photo and scan);
// ground_truth/ grades the result. The figures and the targets are in docs/accuracy.md
// ("Registration"); FACECAP_FUSION_TEST_SIZE=640x512 runs the same tests on a larger session (how
// the 640x512 figures there were measured; the bounds below are for 320x256).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>
#include <opencv2/imgproc.hpp>

#include "facecap/session/session.h"
#include "facecap/core/error.h"
#include "facecap/core/image_io.h"
#include "facecap/fusion/landmarks.h"
#include "facecap/fusion/registration.h"
#include "facecap/fusion/rigid_areas.h"
#include "registration_truth.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace facecap;
using facecap::test::run_facecap;

namespace {

const std::vector<std::string> kTakes = {"neutral", "nose_wrinkle", "brow_raise", "mouth_open_wide"};

std::string session_size() {
  const char* size = std::getenv("FACECAP_FUSION_TEST_SIZE");
  return size ? size : "320x256";
}

struct Session {
  test::ScratchDir dir{"fusion_registration"};
  fs::path path = dir / "session";
  Rig rig, true_rig;
  std::map<std::string, fusion::TakeCapture> takes;
  std::map<std::string, fs::path> take_dirs;  // each take's counted attempt
  std::map<std::string, test::TakeTruth> truth;
  fusion::TakeRegistration neutral;

  Session() {
    std::string takes_flag;
    for (const auto& t : kTakes) takes_flag += (takes_flag.empty() ? "" : ",") + t;
    auto r = run_facecap({"sim", "session", "--out", path.string(), "--size", session_size(), "--takes", takes_flag}, 600);
    if (r.exit_code != 0) throw std::runtime_error("sim session: " + r.err);
    r = run_facecap({"calib", "rig", "--board", (path / "calibration" / "board.yaml").string(), "--captures",
                     (path / "calibration").string(), "--out", (dir / "rig.yaml").string()});
    if (r.exit_code != 0) throw std::runtime_error("calib rig: " + r.err);
    rig = read_rig_file(dir / "rig.yaml");
    true_rig = read_rig_file(path / "ground_truth" / "rig.yaml");  // grading only: drawing the true surface
    const session::Session recorded = session::read_session(path);
    for (const auto& t : kTakes) {
      take_dirs.emplace(t, recorded.photo_path(t).parent_path());
      takes.emplace(t, fusion::read_take(take_dirs.at(t), t, rig));
      truth.emplace(t, test::read_take_truth(path, t));
    }
    neutral = fusion::register_neutral(takes.at("neutral"), rig);
  }
  cv::Mat true_landmark_mask(const std::string& take) const {
    return fusion::rigid_area_mask(truth.at(take).photo_landmarks, takes.at(take).photo.size());
  }
  // The neutral's nose tip at its photo's instant: where the motions' errors are measured.
  Eigen::Vector3d face_centre() const { return truth.at("neutral").photo_points[30]; }
};

// The ground truth's head poses (head_pose.json) against its landmarks: the motion they give takes
// each landmark from the scan's instant to the photo's (to float rounding of the stored points).
void true_head_poses_move_the_landmarks(const Session& s) {
  SCOPED_TRACE("TrueHeadPosesMoveTheLandmarks");
  for (const auto& t : kTakes) {
    const test::TakeTruth& truth = s.truth.at(t);
    ASSERT_EQ(truth.scan_points.size(), 68u) << t;
    for (std::size_t k = 0; k < 68; ++k)
      EXPECT_LT((truth.photo_from_scan() * truth.scan_points[k] - truth.photo_points[k]).norm(), 1e-9) << t << " " << k;
  }
}

// At 320x256 a photo pixel is 1.2 mm on the face: the motion is found to a fraction of it across
// the image and to about a millimetre along the photo camera's axis, which a photo sees poorly (the
// depth prior of photo_scan_motion.h holds it). Measured (seed 1): at most 0.30 deg and 1.22 mm
// (mouth_open_wide, whose open mouth each camera sees into differently), 0.31-0.40 mm for the
// others; without the correction 0.19-0.39 deg and 0.27-1.07 mm.
void photo_vs_scan_motion_within_a_pixel(const Session& s) {
  SCOPED_TRACE("PhotoVsScanMotionWithinAPixel");
  for (const auto& t : kTakes) {
    const fusion::TakeCapture& take = s.takes.at(t);
    const fusion::PhotoScanMotion m = t == "neutral" ? s.neutral.photo_scan
                                                     : fusion::estimate_photo_from_scan(take.photo, take.scan, s.rig);
    const test::TakeTruth& truth = s.truth.at(t);
    const auto e = test::motion_error(m.photo_from_scan, truth.photo_from_scan(), truth.photo_points[30]);
    std::cout << t << ": " << m.FullReport() << "  error " << e.degrees << " deg, " << e.mm << " mm\n";
    EXPECT_LT(e.degrees, 0.5) << t;
    EXPECT_LT(e.mm, 1.5) << t;
  }
}

// The rigid areas from the true photo landmarks (the detector's points replace them once fusion has
// its detector). Measured (seed 1, 320x256): 0.53 deg / 0.35 mm (nose_wrinkle), 0.15 deg / 1.31 mm
// (brow_raise), 0.22 deg / 1.42 mm (mouth_open_wide); both takes' photo-vs-scan errors add in. The
// residual is the scans' noise on the rigid skin: at most 0.2 mm RMS; 75 % or more inliers, since
// brow_raise moves the forehead's own skin (measured 78.5 % there, 97 % in the others).
void upper_bound_neutral_from_take_on_true_landmark_areas(const Session& s) {
  SCOPED_TRACE("UpperBoundNeutralFromTakeOnTrueLandmarkAreas");
  const cv::Mat neutral_mask = s.true_landmark_mask("neutral");
  for (const auto& t : kTakes) {
    if (t == "neutral") continue;
    const fusion::TakeRegistration r = fusion::register_take(s.takes.at(t), s.true_landmark_mask(t),
                                                             s.takes.at("neutral"), s.neutral, neutral_mask, s.rig);
    const Rigid3d truth = s.truth.at("neutral").rig_from_head_photo * s.truth.at(t).rig_from_head_photo.inverse();
    const auto e = test::motion_error(r.neutral_from_take, truth, s.face_centre());
    std::cout << r.FullReport() << "  neutral_from_take error " << e.degrees << " deg, " << e.mm << " mm\n";
    EXPECT_LT(e.degrees, 0.75) << t;
    EXPECT_LT(e.mm, 2.0) << t;
    EXPECT_LT(r.to_neutral.rms_m, 0.0002) << t;
    EXPECT_GT(r.to_neutral.inlier_share, 0.75) << t;
  }
}

// The same with the rigid areas from the landmark detector (fusion/landmarks.h) on each photo: the
// pipeline as the build runs it. Measured (seed 1, 320x256): see the output; the bounds are the
// upper bound's, since the areas sit well inside the forehead and the nose's ridge and a few
// pixels of landmark error move them over rigid skin still.
void neutral_from_take_on_detected_landmark_areas(const Session& s) {
  fusion::LandmarkDetector detector = fusion::LandmarkDetector::load_default();
  auto mask = [&](const std::string& take) {
    const fusion::TakeCapture& t = s.takes.at(take);
    return fusion::rigid_area_mask(detector.detect(t.photo, "take " + take).points, t.photo.size());
  };
  const cv::Mat neutral_mask = mask("neutral");
  for (const auto& t : kTakes) {
    if (t == "neutral") continue;
    const fusion::TakeRegistration r =
        fusion::register_take(s.takes.at(t), mask(t), s.takes.at("neutral"), s.neutral, neutral_mask, s.rig);
    const Rigid3d truth = s.truth.at("neutral").rig_from_head_photo * s.truth.at(t).rig_from_head_photo.inverse();
    const auto e = test::motion_error(r.neutral_from_take, truth, s.face_centre());
    std::cout << t << " (detected areas): " << r.to_neutral.FullReport() << "  neutral_from_take error " << e.degrees
              << " deg, " << e.mm << " mm\n";
    EXPECT_LT(e.degrees, 0.75) << t;
    EXPECT_LT(e.mm, 2.0) << t;
  }
}

// A known motion (1.5 deg about a tilted axis through the face, 3 mm across, 4 mm along) applied to
// the neutral's whole scan is undone by aligning the scan to its moved copy: both hold the same
// points, so only ICP's convergence limits it (measured: under 1e-4 deg and 1e-3 mm).
void known_rigid_motion_is_recovered(const Session& s) {
  SCOPED_TRACE("KnownRigidMotionIsRecovered");
  const fusion::TakeCapture& n = s.takes.at("neutral");
  const fusion::AreaPoints source = fusion::area_points(n.scan, Rigid3d::identity(), s.rig, cv::Mat(), 2);
  const Eigen::Vector3d centre = source.points.rowwise().mean().cast<double>();
  const Rigid3d about_centre(Eigen::Quaterniond::Identity(), centre);
  const Rigid3d moved_from_source = about_centre *
                                    Rigid3d(Eigen::Quaterniond(Eigen::AngleAxisd(1.5 * M_PI / 180, Eigen::Vector3d(1, 2, 0.5).normalized())),
                                            Eigen::Vector3d(0.003, -0.002, 0.004)) *
                                    about_centre.inverse();
  fusion::AreaPoints target = source;
  for (long i = 0; i < source.size(); ++i) {
    target.points.col(i) = (moved_from_source * source.points.col(i).cast<double>()).cast<float>();
    target.normals.col(i) = (moved_from_source.rotation * source.normals.col(i).cast<double>()).cast<float>();
  }
  const fusion::ScanAlignment a = fusion::align_areas(source, target);
  const auto e = test::motion_error(a.target_from_source, moved_from_source, centre);
  std::cout << a.FullReport() << "  error " << e.degrees << " deg, " << e.mm << " mm\n";
  EXPECT_LT(e.degrees, 0.01);
  EXPECT_LT(e.mm, 0.01);
  EXPECT_GT(a.inlier_share, 0.99);
}

// The neutral's depth map in its photo against the true surface drawn into the photo camera, over
// the true surface's pixels away from its outline. Measured (seed 1, 320x256): 0.25 mm RMS, mean
// +0.12 mm, over 30 % of those pixels: the scan sees the face and the front of the neck, the truth
// also the scalp, ears and shoulders. The bound, 0.5 mm, is the final models' target
// (docs/accuracy.md) at 1280x1024: at a quarter of that resolution registration must already meet it.
void aligned_depth_matches_true_surface(const Session& s) {
  SCOPED_TRACE("AlignedDepthMatchesTrueSurface");
  const cv::Mat truth = test::true_depth(s.path, "neutral", s.true_rig, "photo");
  const cv::Mat& depth = s.neutral.depth.depth;
  cv::Mat surface = truth == truth;
  cv::erode(surface, surface, cv::Mat(), cv::Point(-1, -1), 2);
  double sum = 0, mean = 0;
  long n = 0, seen = 0;
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x) {
      if (!surface.at<uchar>(y, x)) continue;
      ++seen;
      const double e = double(depth.at<float>(y, x)) - double(truth.at<float>(y, x));
      if (!std::isfinite(e)) continue;
      sum += e * e;
      mean += e;
      ++n;
    }
  const double rms_mm = std::sqrt(sum / double(std::max(n, 1L))) * 1000, coverage = double(n) / double(seen);
  std::cout << s.neutral.depth.FullReport() << "  RMS " << rms_mm << " mm (mean " << mean / double(n) * 1000
            << " mm) over " << n << " of " << seen << " true pixels\n";
  EXPECT_LT(rms_mm, 0.5);
  EXPECT_GT(coverage, 0.25);
}

// The forehead in the range camera: below the top of the scan in the scan's middle column.
cv::Rect forehead_block(const cv::Mat& depth) {
  cv::Mat valid = depth == depth;
  const cv::Moments m = cv::moments(valid, true);
  const int x = int(m.m10 / m.m00);
  int top = 0;
  while (top < depth.rows && !valid.at<uchar>(top, x)) ++top;
  return {x - 1, top + depth.rows / 12, 3, 3};
}

// A hole punched into the scan on smooth skin (the forehead) is filled, close to what the scan held
// there; the depth map without the hole is the reference (the fit's error on skin at 320x256 is
// the scan's noise, under 0.5 mm).
void smooth_hole_is_filled(const Session& s) {
  SCOPED_TRACE("SmoothHoleIsFilled");
  structured_light::RangeScan scan = s.takes.at("neutral").scan;
  scan.depth = scan.depth.clone();
  const cv::Rect block = forehead_block(scan.depth);  // range camera px
  ASSERT_EQ(cv::countNonZero(scan.depth(block) == scan.depth(block)), 9) << "the forehead is not in the scan there";
  scan.depth(block).setTo(std::numeric_limits<float>::quiet_NaN());
  const Rigid3d motion = s.neutral.photo_scan.photo_from_scan;
  const fusion::AlignedDepth with_hole = fusion::depth_in_photo(scan, motion, s.rig);
  ASSERT_GT(with_hole.filled_pixels, 0) << with_hole.FullReport();
  const cv::Mat& reference = s.neutral.depth.depth;
  double worst = 0;
  for (int y = 0; y < reference.rows; ++y)
    for (int x = 0; x < reference.cols; ++x)
      if (with_hole.filled.at<uchar>(y, x) && !s.neutral.depth.filled.at<uchar>(y, x))
        worst = std::max(worst, std::abs(double(with_hole.depth.at<float>(y, x) - reference.at<float>(y, x))));
  std::cout << with_hole.FullReport() << "  worst filled error " << worst * 1000 << " mm\n";
  EXPECT_LT(worst, 0.0005);
}

// Bad input names the take, in one line, with the exit code of bad data.
std::string expect_take_error(const std::function<void()>& f, const std::string& take, ErrorKind kind) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), kind) << e.what();
    EXPECT_EQ(exit_code_for(e.kind()), 3) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("take " + take + ":", 0), 0u) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no error for take " << take;
  return "";
}

void missing_scan_names_the_take(const Session& s) {
  SCOPED_TRACE("MissingScanNamesTheTake");
  const test::ScratchDir dir("fusion_registration_missing");
  fs::copy_file(s.take_dirs.at("brow_raise") / "photo.png", dir / "photo.png");
  expect_take_error([&] { fusion::read_take(dir.path(), "brow_raise", s.rig); }, "brow_raise",
                    ErrorKind::file_not_found);
}

void undecodable_scan_names_the_take(const Session& s) {
  SCOPED_TRACE("UndecodableScanNamesTheTake");
  const test::ScratchDir dir("fusion_registration_black");
  fs::copy(s.take_dirs.at("brow_raise"), dir.path(), fs::copy_options::recursive);
  for (const auto& f : fs::directory_iterator(dir / "scan" / "frames")) {
    const cv::Mat frame = read_image(f.path());
    write_image(f.path(), cv::Mat(frame.size(), frame.type(), cv::Scalar(0)));  // the projector never lit the face
  }
  expect_take_error([&] { fusion::read_take(dir.path(), "brow_raise", s.rig); }, "brow_raise", ErrorKind::malformed);
}

void rig_of_other_sizes_names_the_take(const Session& s) {
  SCOPED_TRACE("RigOfOtherSizesNamesTheTake");
  for (const char* device : {"photo", "range_camera"}) {
    Rig other = s.rig;
    for (RigDevice& d : other.devices)
      if (d.name == device) d.model = CameraModel(d.model.width() * 2, d.model.height() * 2, d.model.params());
    const std::string message = expect_take_error(
        [&] { fusion::read_take(s.take_dirs.at("neutral"), "neutral", other); }, "neutral", ErrorKind::inconsistent);
    EXPECT_NE(message.find(device == std::string("photo") ? "photo camera" : "range camera"), std::string::npos) << message;
  }
}

void photo_of_another_face_is_refused(const Session& s) {
  SCOPED_TRACE("PhotoOfAnotherFaceIsRefused");
  fusion::TakeCapture take = s.takes.at("brow_raise");
  cv::Mat other(take.photo.size(), take.photo.type(), cv::Scalar(0, 0, 0));
  cv::randu(other, cv::Scalar::all(0), cv::Scalar::all(255));  // noise: no face at all
  take.photo = other;
  std::cout << expect_take_error(
                   [&] { fusion::register_take(take, cv::Mat(), s.takes.at("neutral"), s.neutral, cv::Mat(), s.rig); },
                   "brow_raise", ErrorKind::malformed)
            << "\n";
}

// One session, rendered once for every check (CTest runs each TEST in a process of its own). Only
// upper_bound_neutral_from_take_on_true_landmark_areas reads the true landmarks (hence the name).
TEST(FusionRegistration, MovingSubjectWithUpperBoundOnTrueLandmarkAreas) {
  const Session s;
  true_head_poses_move_the_landmarks(s);
  photo_vs_scan_motion_within_a_pixel(s);
  upper_bound_neutral_from_take_on_true_landmark_areas(s);
  neutral_from_take_on_detected_landmark_areas(s);
  known_rigid_motion_is_recovered(s);
  aligned_depth_matches_true_surface(s);
  smooth_hole_is_filled(s);
  missing_scan_names_the_take(s);
  undecodable_scan_names_the_take(s);
  rig_of_other_sizes_names_the_take(s);
  photo_of_another_face_is_refused(s);
}

}  // namespace
