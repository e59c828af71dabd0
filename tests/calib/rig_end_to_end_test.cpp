// facecap calib rig and calib check end to end on rendered captures: a small virtual rig (photo
// camera, range camera, projector) looks at a charuco_apriltag board in several poses; the test
// renders the photos and the range camera's Gray-code frames (board albedo x projected pattern)
// with core's camera model and structured_light's OpenCV-layout sequence, writes the captures folder of
// docs/formats.md, and runs the real commands on it. (The full virtual rig, with defocus, gamma
// and the 20-seed checks of docs/accuracy.md, is `facecap sim calib`: virtual_rig_test.cpp.)
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "facecap/calib/board.h"
#include "facecap/calib/board_render.h"
#include "facecap/core/image_io.h"
#include "facecap/core/rig.h"
#include "facecap/structured_light/scan_frames.h"
#include "facecap/structured_light/sequence.h"
#include "test_support.h"

namespace facecap::calib {
namespace {

namespace fs = std::filesystem;
constexpr double kDeg = M_PI / 180;
constexpr double kTexturePpm = 5000;  // 0.2 mm per texture pixel
constexpr int kTextureMargin = 10;

const BoardSpec& board() {
  static const BoardSpec spec = parse_board(
      "type: charuco_apriltag\nsquares_x: 9\nsquares_y: 7\nsquare_size: 0.03\nmarker_size: 0.022\ndictionary: tag36h11\n",
      "board.yaml");
  return spec;
}

Rig true_rig() {
  Rig rig;
  auto rot = [](double deg, Eigen::Vector3d axis) { return Eigen::Quaterniond(Eigen::AngleAxisd(deg * kDeg, axis.normalized())); };
  rig.devices.push_back({"photo", DeviceKind::camera, CameraModel(800, 640, {1150, 1151, 402, 318, -0.08, 0.05, 0, 0, 0}),
                         Rigid3d(), {}, {}, {}});
  rig.devices.push_back({"range_camera", DeviceKind::camera,
                         CameraModel(800, 640, {1050, 1050, 398, 325, -0.05, 0.02, 0, 0, 0}),
                         Rigid3d(rot(-8, {0, 1, 0}), Eigen::Vector3d(0.12, 0.005, 0.0)), {}, {}, {}});
  rig.devices.push_back({"range_projector", DeviceKind::projector,
                         CameraModel(512, 384, {640, 640, 256, 250, 0, 0, 0, 0, 0}),
                         Rigid3d(rot(-4, {0, 1, 0}), Eigen::Vector3d(0.06, 0.03, 0.0)), {}, {}, {}});
  return rig;
}

// Per camera pixel: the board point it sees (board frame, metres; NaN off the board plane).
cv::Mat board_points_seen(const RigDevice& device, const Rigid3d& rig_from_board) {
  const CameraModel& m = device.model;
  std::vector<cv::Point2f> pixels;
  for (int v = 0; v < m.height(); ++v)
    for (int u = 0; u < m.width(); ++u) pixels.emplace_back(static_cast<float>(u), static_cast<float>(v));
  const auto& p = m.params();
  const cv::Mat k = (cv::Mat_<double>(3, 3) << p[0], 0, p[2], 0, p[1], p[3], 0, 0, 1);
  const cv::Mat dist = (cv::Mat_<double>(1, 5) << p[4], p[5], p[6], p[7], p[8]);
  std::vector<cv::Point2f> rays;
  cv::undistortPoints(pixels, rays, k, dist, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 1e-10));
  const Rigid3d board_from_device = rig_from_board.inverse() * device.rig_from_device;
  const Eigen::Vector3d origin = board_from_device.translation;
  cv::Mat out(m.height(), m.width(), CV_32FC2);
  for (int i = 0; i < static_cast<int>(rays.size()); ++i) {
    const Eigen::Vector3d dir = board_from_device.rotation * Eigen::Vector3d(rays[static_cast<size_t>(i)].x, rays[static_cast<size_t>(i)].y, 1);
    const double s = -origin.z() / dir.z();
    const Eigen::Vector3d x = origin + s * dir;
    out.at<cv::Vec2f>(i / m.width(), i % m.width()) =
        s > 0 ? cv::Vec2f(static_cast<float>(x.x()), static_cast<float>(x.y())) : cv::Vec2f(NAN, NAN);
  }
  return out;
}

// Board albedo (0..1) at the points, from the render (blurred to about a camera pixel).
cv::Mat albedo_at(const cv::Mat& points, const cv::Mat& texture) {
  cv::Mat map(points.size(), CV_32FC2);
  for (int v = 0; v < points.rows; ++v)
    for (int u = 0; u < points.cols; ++u) {
      const cv::Vec2f b = points.at<cv::Vec2f>(v, u);
      map.at<cv::Vec2f>(v, u) = std::isnan(b[0]) ? cv::Vec2f(-100, -100)
                                                 : cv::Vec2f(static_cast<float>(kTextureMargin - 0.5 + b[0] * kTexturePpm),
                                                             static_cast<float>(kTextureMargin - 0.5 + b[1] * kTexturePpm));
    }
  cv::Mat out;
  cv::remap(texture, out, map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0.5));
  return out;
}

cv::Mat to8(const cv::Mat& f, std::mt19937& rng) {
  cv::Mat noise(f.size(), CV_32F);
  cv::randn(noise, 0, 1.5);
  (void)rng;
  cv::Mat out;
  cv::Mat(f + noise).convertTo(out, CV_8U);
  return out;
}

// Writes DIR with `n` poses; returns the rig_from_board of each.
void write_captures(const fs::path& dir, const Rig& rig, int n, unsigned seed) {
  std::mt19937 rng(seed);
  cv::theRNG().state = seed;
  std::uniform_real_distribution<double> u(-1, 1);
  cv::Mat texture;
  render_board(board(), kTexturePpm, kTextureMargin).convertTo(texture, CV_32F, 1 / 255.0);
  cv::GaussianBlur(texture, texture, cv::Size(0, 0), 1.0);
  const auto& proj = rig.require("range_projector");
  const structured_light::PatternSequence sequence =
      structured_light::opencv_graycode_layout(proj.model.width(), proj.model.height());
  std::vector<cv::Mat> patterns;
  for (int i = 0; i < sequence.size(); ++i) patterns.push_back(sequence.render(i));
  nlohmann::json manifest = {{"format", "facecap-calib-captures"}, {"version", 1}, {"board", "board.yaml"}, {"poses", nlohmann::json::array()}};
  test::write_text(dir / "board.yaml", format_board(board()));
  for (int p = 0; p < n; ++p) {
    char name[8];
    std::snprintf(name, sizeof name, "%03d", p);
    manifest["poses"].push_back(name);
    const Eigen::Vector3d axis(u(rng), u(rng), 0.2 * u(rng));
    const Eigen::Quaterniond r(Eigen::AngleAxisd((12 + 18 * std::abs(u(rng))) * kDeg, axis.normalized()));
    const Eigen::Vector3d at(0.05 + 0.04 * u(rng), 0.02 + 0.03 * u(rng), 0.55 + 0.05 * u(rng));
    const Rigid3d rig_from_board(r, at - r * Eigen::Vector3d(board().width_m() / 2, board().height_m() / 2, 0));
    const fs::path pose_dir = dir / "poses" / name;
    fs::create_directories(pose_dir);
    // Photo: ambient light on the board.
    const cv::Mat photo_albedo = albedo_at(board_points_seen(rig.require("photo"), rig_from_board), texture);
    write_image(pose_dir / "photo.png", to8(photo_albedo * 220 + 20, rng));
    // Range camera: projector light (pattern) on the board's albedo, plus a little ambient.
    const auto& cam = rig.require("range_camera");
    const cv::Mat points = board_points_seen(cam, rig_from_board);
    const cv::Mat albedo = albedo_at(points, texture) * 0.85 + 0.15;
    const Rigid3d proj_from_board = proj.rig_from_device.inverse() * rig_from_board;
    cv::Mat proj_pixel(points.size(), CV_32SC2, cv::Scalar(-1, -1));
    for (int v = 0; v < points.rows; ++v)
      for (int x = 0; x < points.cols; ++x) {
        const cv::Vec2f b = points.at<cv::Vec2f>(v, x);
        if (std::isnan(b[0])) continue;
        const auto q = proj.model.project(proj_from_board * Eigen::Vector3d(b[0], b[1], 0));
        if (q && proj.model.in_image(*q))
          proj_pixel.at<cv::Vec2i>(v, x) = cv::Vec2i(static_cast<int>(std::lround(q->x())), static_cast<int>(std::lround(q->y())));
      }
    std::vector<cv::Mat> frames;
    for (size_t f = 0; f < patterns.size(); ++f) {
      cv::Mat light(points.size(), CV_32F, cv::Scalar(0));
      for (int v = 0; v < points.rows; ++v)
        for (int x = 0; x < points.cols; ++x) {
          const cv::Vec2i q = proj_pixel.at<cv::Vec2i>(v, x);
          if (q[0] < 0) continue;
          light.at<float>(v, x) = patterns[f].at<unsigned char>(q[1], q[0]) / 255.f;
        }
      frames.push_back(to8(albedo.mul(light * 225 + 12), rng));
    }
    structured_light::write_scan_frames(pose_dir / "range", sequence, frames);  // with sequence.json
  }
  test::write_text(dir / "manifest.json", manifest.dump(2));
}

TEST(RigEndToEnd, CalibRigRecoversTheRenderedRigAndCalibCheckJudgesIt) {
  test::ScratchDir dir("calib_rig_e2e");
  const Rig truth = true_rig();
  write_captures(dir / "solve", truth, 8, 1);
  write_captures(dir / "holdout", truth, 3, 2);
  const std::string rig_path = (dir / "rig.yaml").string();
  auto r = test::run_facecap({"--json", "calib", "rig", "--board", (dir / "solve" / "board.yaml").string(), "--captures",
                              (dir / "solve").string(), "--out", rig_path, "--projector", "512x384", "--report",
                              (dir / "report").string()},
                             600);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Rig got = read_rig_file(rig_path);
  for (const char* name : {"photo", "range_camera", "range_projector"}) {
    const RigDevice& g = got.require(name);
    const RigDevice& t = truth.require(name);
    std::cerr << name << ": fx " << g.model.fx() << " (true " << t.model.fx() << " sigma " << (*g.params_stddev)[0]
              << "), t err " << translation_error(g.rig_from_device, t.rig_from_device) * 1000 << " mm, rot err "
              << rotation_error(g.rig_from_device, t.rig_from_device) / kDeg << " deg\n";
    // Rendered with bilinear texture sampling and 8-bit noise, 8 poses: focal lengths to 0.5 %,
    // extrinsics to 1 mm and 0.1 deg are what such images support (sigmas printed above).
    EXPECT_NEAR(g.model.fx(), t.model.fx(), 0.005 * t.model.fx()) << name;
    EXPECT_LT(translation_error(g.rig_from_device, t.rig_from_device), 0.001) << name;
    EXPECT_LT(rotation_error(g.rig_from_device, t.rig_from_device), 0.1 * kDeg) << name;
  }
  EXPECT_TRUE(fs::exists(dir / "report" / "report.html"));
  EXPECT_NE(test::run_process("/bin/grep", {"-c", "<svg", (dir / "report" / "report.html").string()}).out, "0\n");

  // The held-out captures pass the check; a rig with the range camera moved 5 mm does not.
  r = test::run_facecap({"--json", "calib", "check", "--rig", rig_path, "--captures", (dir / "holdout").string(),
                         "--projector", "512x384"},
                        600);
  EXPECT_EQ(r.exit_code, 0) << r.err << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_LT(j["range_rms_mm"].get<double>(), 1.0);
  Rig moved = got;
  for (RigDevice& d : moved.devices)
    if (d.name == "range_camera") d.rig_from_device.translation.x() += 0.005;
  write_rig_file(moved, dir / "moved.yaml");
  r = test::run_facecap({"--json", "calib", "check", "--rig", (dir / "moved.yaml").string(), "--captures",
                         (dir / "holdout").string(), "--projector", "512x384"},
                        600);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("moved.yaml"), std::string::npos) << r.err;
  EXPECT_EQ(r.err_lines().size(), 1u) << r.err;
  // The envelope agrees with the exit code: the figures, passed false, ok false and the error.
  const auto failed = nlohmann::json::parse(r.out);
  EXPECT_EQ(failed["ok"], false);
  EXPECT_EQ(failed["passed"], false);
  EXPECT_EQ(failed["error"]["kind"], "check_failed");
  EXPECT_EQ(failed["error"]["exit_code"], 1);
  EXPECT_GT(failed["range_rms_mm"].get<double>(), j["range_rms_mm"].get<double>());
}

}  // namespace
}  // namespace facecap::calib
