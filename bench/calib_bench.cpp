// Calibration speed: tag and corner detection per 1280x1024 image, and a 30-view solve.
#include <benchmark/benchmark.h>

#include <opencv2/imgproc.hpp>
#include <random>

#include "facecap/calib/board_detector.h"
#include "facecap/calib/board_render.h"
#include "facecap/calib/camera_calibration.h"
#include "facecap/calib/tag_detector.h"
#include "facecap/core/image_io.h"

namespace facecap::calib {
namespace {

BoardSpec board() {
  return parse_board("type: charuco_apriltag\nsquares_x: 12\nsquares_y: 9\nsquare_size: 0.03\nmarker_size: 0.022\n"
                     "dictionary: tag36h11\n",
                     "bench.yaml");
}

// A 1280x1024 frame with the board seen obliquely (a perspective warp of its render) and blurred.
cv::Mat board_frame() {
  const cv::Mat flat = render_board(board(), 2800, 20);  // ~1050 px across
  const std::vector<cv::Point2f> src = {{0, 0}, {float(flat.cols), 0}, {float(flat.cols), float(flat.rows)}, {0, float(flat.rows)}};
  const std::vector<cv::Point2f> dst = {{140, 120}, {1150, 60}, {1210, 960}, {90, 900}};
  cv::Mat frame;
  cv::warpPerspective(flat, frame, cv::getPerspectiveTransform(src, dst), cv::Size(1280, 1024), cv::INTER_AREA,
                      cv::BORDER_CONSTANT, cv::Scalar(128));
  cv::GaussianBlur(frame, frame, cv::Size(0, 0), 0.8);
  return frame;
}

void BM_TagDetection1280x1024(benchmark::State& state) {
  const cv::Mat frame = board_frame();
  TagDetectorOptions options;
  options.quad_decimate = static_cast<double>(state.range(0));
  const TagDetector detector(options);
  size_t tags = 0;
  for (auto _ : state) tags = detector.detect(frame).size();
  state.counters["tags"] = static_cast<double>(tags);
}
BENCHMARK(BM_TagDetection1280x1024)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_CharucoApriltagCorners1280x1024(benchmark::State& state) {
  const cv::Mat frame = board_frame();
  const BoardDetector detector(board());
  size_t corners = 0;
  for (auto _ : state) corners = detector.detect(frame).size();
  state.counters["corners"] = static_cast<double>(corners);
}
BENCHMARK(BM_CharucoApriltagCorners1280x1024)->Unit(benchmark::kMillisecond);

void BM_ChessboardCornersRealProcam1280x1024(benchmark::State& state) {
  const cv::Mat frame =
      read_image(std::string(FACECAP_BENCH_SHARED_DATA) + "/structured_light/procam-graycode/capture_0/graycode_40.png");
  const BoardDetector detector(parse_board("type: chessboard\nsquares_x: 10\nsquares_y: 8\nsquare_size: 0.075\n", "c.yaml"));
  size_t corners = 0;
  for (auto _ : state) corners = detector.detect(frame).size();
  state.counters["corners"] = static_cast<double>(corners);
}
BENCHMARK(BM_ChessboardCornersRealProcam1280x1024)->Unit(benchmark::kMillisecond);

// 30 synthetic views (0.1 px noise) of the 12x9 board: the solve alone, then with
// cross-validation and leave-one-out view judging.
void BM_Solve30Views(benchmark::State& state) {
  const CameraModel truth(1280, 1024, {1850, 1852, 645, 508, -0.12, 0.09, 0.0004, -0.0003, 0});
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  std::normal_distribution<double> noise(0, 0.1);
  std::vector<CalibrationView> views;
  const BoardSpec spec = board();
  for (int v = 0; v < 30; ++v) {
    const Eigen::Vector3d axis(u(rng), u(rng), 0.3 * u(rng));
    const Eigen::Quaterniond r(Eigen::AngleAxisd((20 + 25 * std::abs(u(rng))) * M_PI / 180, axis.normalized()));
    const Eigen::Vector3d at(0.1 * u(rng), 0.08 * u(rng), 0.5 + 0.1 * u(rng));
    const Rigid3d pose(r, at - r * Eigen::Vector3d(spec.width_m() / 2, spec.height_m() / 2, 0));
    CalibrationView view{"v" + std::to_string(v), {}};
    view.observation.image_width = 1280;
    view.observation.image_height = 1024;
    for (const BoardPoint& p : board_corners(spec)) {
      const auto px = truth.project(pose * p.position);
      if (!px || !truth.in_image(*px)) continue;
      view.observation.ids.push_back(p.id);
      view.observation.pixels.push_back(*px + Eigen::Vector2d(noise(rng), noise(rng)));
    }
    views.push_back(view);
  }
  CameraCalibrationOptions options;
  options.fix_k3();
  options.cross_validate = options.judge_views = state.range(0) != 0;
  double fx = 0;
  for (auto _ : state) fx = calibrate_camera(spec, views, 1280, 1024, options).model.fx();
  state.counters["fx_error_px"] = fx - truth.fx();
}
BENCHMARK(BM_Solve30Views)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace facecap::calib

BENCHMARK_MAIN();
