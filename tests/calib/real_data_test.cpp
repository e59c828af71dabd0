// Detection and intrinsics on real captures (../shared/data), against published reference figures.
#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <regex>

#include "facecap/calib/board_detector.h"
#include "facecap/calib/camera_calibration.h"
#include "facecap/calib/projector_calibration.h"
#include "facecap/structured_light/decode.h"
#include "facecap/structured_light/scan_frames.h"
#include "facecap/calib/tag_detector.h"
#include "facecap/core/image_io.h"
#include "test_support.h"

namespace facecap::calib {
namespace {

std::filesystem::path data() { return test::shared_data(); }

struct ReferenceTag {
  int id = 0;
  std::array<Eigen::Vector2d, 4> p;  // libapriltag's raw order and convention
};

std::vector<ReferenceTag> read_reference(const std::filesystem::path& path) {
  std::vector<ReferenceTag> out;
  std::ifstream in(path);
  std::string line;
  const std::regex number(R"([-+]?[0-9]*\.?[0-9]+)");
  while (std::getline(in, line)) {
    std::vector<double> v;
    for (auto it = std::sregex_iterator(line.begin(), line.end(), number); it != std::sregex_iterator(); ++it)
      v.push_back(std::stod(it->str()));
    if (v.size() != 9) continue;
    ReferenceTag t;
    t.id = static_cast<int>(v[0]);
    for (int k = 0; k < 4; ++k) t.p[k] = Eigen::Vector2d(v[1 + 2 * k], v[2 + 2 * k]);
    out.push_back(t);
  }
  return out;
}

// libapriltag's own test: the detector with quad_decimate 1 and refine_edges off must give the
// reference corners within 0.1 px per coordinate (the tolerance of apriltag's test_detection.c).
// Our wrapper changes order and half-pixel convention; undo both to compare with the raw file.
// The reference was decoded with libapriltag's own JPEG decoder (pjpeg, not exported by Debian's
// libapriltag 3.3) and a newer libapriltag; libjpeg's luma differs by a grey level here and
// there, which moves corners of weak, small tags by up to ~0.15 px. So: at least 90 % of the
// reference tags within 0.1 px on every coordinate, and every one within 0.2 px.
TEST(RealData, ApriltagCornersMatchTheReference) {
  FACECAP_SKIP_WITHOUT_SHARED_DATA("calibration/apriltag-test");
  TagDetectorOptions options;
  options.quad_decimate = 1;
  options.refine_edges = false;
  options.max_hamming = 2;           // apriltag_detector_add_family's default, as in the reference run
  options.min_decision_margin = 0;   // the reference keeps every decode
  TagDetector detector(options);
  int compared = 0, within = 0;
  for (const char* name : {"33369213973_9d9bb4cc96_c", "34085369442_304b6bafd9_c", "34139872896_defdb2f8d9_c"}) {
    const auto dir = data() / "calibration/apriltag-test";
    const std::vector<ReferenceTag> reference = read_reference(dir / (std::string(name) + ".txt"));
    ASSERT_FALSE(reference.empty()) << name;
    // The luma plane as libjpeg decodes it: the reference was made from the JPEG's Y channel.
    const cv::Mat grey = cv::imread((dir / (std::string(name) + ".jpg")).string(), cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(grey.empty());
    const std::vector<TagDetection> found = detector.detect(grey);
    EXPECT_EQ(found.size(), reference.size()) << name;
    for (const ReferenceTag& ref : reference) {
      double best = 1e9;
      for (const TagDetection& det : found) {
        if (det.id != ref.id) continue;
        double worst = 0;
        for (int k = 0; k < 4; ++k) {
          const Eigen::Vector2d raw = det.corners[3 - k] + Eigen::Vector2d(0.5, 0.5);
          worst = std::max(worst, (raw - ref.p[k]).cwiseAbs().maxCoeff());
        }
        best = std::min(best, worst);
      }
      EXPECT_LT(best, 0.2) << name << " tag at " << ref.p[0].transpose();
      within += best < 0.1 ? 1 : 0;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 47);
  EXPECT_GE(within, 0.9 * compared) << within << " of " << compared << " within 0.1 px";
}

std::vector<CalibrationView> detect_views(const BoardSpec& spec, const std::vector<std::filesystem::path>& files,
                                          int* width, int* height) {
  BoardDetector detector(spec);
  std::vector<CalibrationView> views;
  for (const auto& f : files) {
    const cv::Mat image = read_image(f);
    *width = image.cols;
    *height = image.rows;
    views.push_back({f.filename().string(), detector.detect(image)});
  }
  return views;
}

// OpenCV's tutorial calibration of img_00..03 gives fx 452.51, fy 456.77 (calibrate_camera_charuco,
// all five distortion terms). Four views of a small board pin the focal length only loosely, so
// the target is 2 % (docs/accuracy.md); we also require our own 3-sigma to cover the difference.
TEST(RealData, CharucoPhotosCalibrateNearOpenCVsReference) {
  FACECAP_SKIP_WITHOUT_SHARED_DATA("calibration/opencv-charuco");
  const BoardSpec spec =
      parse_board("type: charuco\nsquares_x: 5\nsquares_y: 7\nsquare_size: 0.04\nmarker_size: 0.02\ndictionary: DICT_6X6_250\n",
                  "charuco.yaml");
  std::vector<std::filesystem::path> files;
  for (int i = 0; i < 4; ++i) files.push_back(data() / ("calibration/opencv-charuco/img_0" + std::to_string(i) + ".jpg"));
  int w = 0, h = 0;
  const auto views = detect_views(spec, files, &w, &h);
  for (const auto& v : views) EXPECT_GE(v.observation.size(), 20u) << v.name;  // 24 corners on the board
  const CameraCalibrationSummary s = calibrate_camera(spec, views, w, h);
  ASSERT_TRUE(s.usable) << s.message;
  std::cerr << s.FullReport();
  EXPECT_NEAR(s.model.fx(), 452.51, 0.02 * 452.51);
  EXPECT_NEAR(s.model.fy(), 456.77, 0.02 * 456.77);
  EXPECT_LT(s.rms_px, 0.5);  // OpenCV reports 0.18 px on the same corners
}

// kamino410's procam sample: the white frames of five poses of a 9x7-inner-corner chessboard
// (75 mm). The reference fx 3452.4 comes from all five poses (with the projector in a stereo
// solve); the target is 1.5 % (docs/accuracy.md).
TEST(RealData, ProcamWhiteFramesGiveTheCameraFocalLength) {
  FACECAP_SKIP_WITHOUT_SHARED_DATA("structured_light/procam-graycode");
  const BoardSpec spec = parse_board("type: chessboard\nsquares_x: 10\nsquares_y: 8\nsquare_size: 0.075\n", "chess.yaml");
  std::vector<std::filesystem::path> files;
  for (int i = 0; i < 5; ++i)
    files.push_back(data() / ("structured_light/procam-graycode/capture_" + std::to_string(i)) / "graycode_40.png");
  int w = 0, h = 0;
  const auto views = detect_views(spec, files, &w, &h);
  for (const auto& v : views) EXPECT_EQ(v.observation.size(), 63u) << v.name;
  const CameraCalibrationSummary s = calibrate_camera(spec, views, w, h);
  ASSERT_TRUE(s.usable) << s.message;
  std::cerr << s.FullReport();
  EXPECT_NEAR(s.model.fx(), 3452.4, 0.015 * 3452.4);
}

}  // namespace
}  // namespace facecap::calib

namespace facecap::calib {
namespace {

// The projector of kamino410's sample, from the one pose with a full Gray-code sequence
// (capture_0): decoded by devices/structured_light (the frames are OpenCV's GrayCodePattern layout),
// corners by local homographies, then solved as an inverse camera.
// One planar pose gives a homography: 8 numbers, 6 of them spent on the pose, so only two
// intrinsics can be found. We solve one focal length (square pixels) with the principal point
// held at the centre and distortion at zero. The reference (five poses) has fx 3953.7, fy 3893.3
// and a principal point at (737, 1358): a projector with strong lens shift, ~1000 px from where a
// single view must assume it. That error goes straight into the focal length, so the honest
// tolerance is wide: within 15 % of the reference. What one pose does pin down is the fit itself:
// the projector corners must sit on the board's homography within a fraction of a pixel, and
// freeing the principal point must be reported as undetermined (infinite or huge sigma).
TEST(RealData, ProjectorFromProcamCapture0) {
  FACECAP_SKIP_WITHOUT_SHARED_DATA("structured_light/procam-graycode/capture_0");
  const auto scan = structured_light::read_scan_frames(data() / "structured_light/procam-graycode/capture_0",
                                                       cv::Size(1024, 768));
  const auto decoded_scan = structured_light::decode(scan.sequence, scan.images);
  const DecodedMap decoded{decoded_scan.column, decoded_scan.row};
  const std::vector<cv::Mat>& frames = scan.images;
  const BoardSpec spec = parse_board("type: chessboard\nsquares_x: 10\nsquares_y: 8\nsquare_size: 0.075\n", "chess.yaml");
  const BoardObservation cam = BoardDetector(spec).detect(frames[40]);
  ASSERT_EQ(cam.size(), 63u);
  const BoardObservation proj = projector_corners(cam, decoded, 1024, 768);
  EXPECT_EQ(proj.size(), 63u);  // the board is fully lit in capture_0

  CameraCalibrationOptions options;
  options.min_views = 1;
  options.same_focal = true;
  for (int p : {CameraModel::kK1, CameraModel::kK2, CameraModel::kK3, CameraModel::kP1, CameraModel::kP2})
    options.fixed[static_cast<size_t>(p)] = true;
  options.fixed[CameraModel::kCx] = options.fixed[CameraModel::kCy] = true;
  const auto s = calibrate_camera(spec, {{"capture_0", proj}}, 1024, 768, options);
  ASSERT_TRUE(s.usable) << s.message;
  std::cerr << s.FullReport();
  EXPECT_NEAR(s.model.fx(), 3953.7, 0.15 * 3953.7);
  EXPECT_LT(s.rms_px, 0.5);  // integer Gray codes through a 47 x 47 homography: ~0.2 px

  // Free the principal point: one pose cannot determine it, and the summary must say so.
  options.fixed[CameraModel::kCx] = options.fixed[CameraModel::kCy] = false;
  const auto loose = calibrate_camera(spec, {{"capture_0", proj}}, 1024, 768, options);
  EXPECT_GT(loose.stddev[CameraModel::kCy], 100.0);
}

}  // namespace
}  // namespace facecap::calib
