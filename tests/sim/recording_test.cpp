// Recordings of the virtual rig: determinism, formats, and what the ground truth holds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "facecap/session/session.h"
#include "facecap/core/file_io.h"
#include "facecap/core/image_io.h"
#include "facecap/core/rig.h"
#include "facecap/structured_light/scan_frames.h"
#include "projector_sight.h"
#include "test_support.h"

namespace facecap {
namespace {
namespace fs = std::filesystem;
using test::run_facecap;
using test::ScratchDir;

std::map<std::string, std::string> all_files(const fs::path& root) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path(), std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    out[fs::relative(e.path(), root).generic_string()] = s.str();
  }
  return out;
}

TEST(SimRecording, SameSeedGivesByteIdenticalScansAndAnotherSeedDoesNot) {
  ScratchDir dir("sim_determinism");
  for (const auto& [name, seed, identity] :
       {std::tuple{"a", "7", "0"}, std::tuple{"b", "7", "0"}, std::tuple{"c", "8", "0"}, std::tuple{"d", "7", "3"},
        std::tuple{"e", "7", "3"}}) {
    const auto r = run_facecap(
        {"sim", "scan", "--out", (dir / name).string(), "--size", "160x128", "--seed", seed, "--identity", identity});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const auto a = all_files(dir / "a"), b = all_files(dir / "b"), c = all_files(dir / "c");
  ASSERT_EQ(a.size(), 42u + 1 + 3);  // frames, sequence.json, ground_truth/{rig.yaml,depth.tiff,subject.json}
  EXPECT_TRUE(a == b) << "the same seed must give the same bytes";
  // Another identity is another face in front of the rig: the same seed and identity give the
  // same bytes, and its frames, true depth and subject file differ from identity 0's.
  const auto d = all_files(dir / "d");
  EXPECT_TRUE(d == all_files(dir / "e")) << "the same seed and identity must give the same bytes";
  EXPECT_TRUE(a.at("frames/040.png") != d.at("frames/040.png"));
  EXPECT_TRUE(a.at("ground_truth/depth.tiff") != d.at("ground_truth/depth.tiff"));
  EXPECT_EQ(nlohmann::json::parse(d.at("ground_truth/subject.json"))["identity"], 3);
  // Another seed draws other noise and another head pose: frames and true depth differ.
  EXPECT_TRUE(a.at("frames/040.png") != c.at("frames/040.png"));
  EXPECT_TRUE(a.at("ground_truth/depth.tiff") != c.at("ground_truth/depth.tiff"));
  EXPECT_TRUE(a.at("ground_truth/rig.yaml") == c.at("ground_truth/rig.yaml"));
}

TEST(SimRecording, PlaneScanDepthIsThePlaneAndFramesFollowThePatterns) {
  ScratchDir dir("sim_plane");
  const auto r = run_facecap({"sim", "scan", "--out", dir.path().string(), "--size", "320x256", "--target", "plane"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto scan = structured_light::read_scan_frames(dir.path());
  ASSERT_EQ(scan.images.size(), 42u);
  EXPECT_EQ(scan.images[0].size(), cv::Size(320, 256));
  const cv::Mat depth = read_image(dir / "ground_truth/depth.tiff");
  ASSERT_EQ(depth.type(), CV_32F);
  // The card stands 0.7 m in front of the rig, turned by 8 and 12 degrees: seen from the range
  // camera its depth lies within a few centimetres of 0.7 m everywhere.
  const float centre = depth.at<float>(128, 160);
  EXPECT_NEAR(centre, 0.70, 0.03);
  // White and black frames (the last two of the OpenCV layout): lit is much brighter than unlit.
  const cv::Scalar white = cv::mean(scan.images[40](cv::Rect(120, 96, 80, 64)));
  const cv::Scalar black = cv::mean(scan.images[41](cv::Rect(120, 96, 80, 64)));
  EXPECT_GT(white[0], 4 * black[0] + 20);
}

TEST(SimRecording, PhaseFramesFollowTheSinusoidAtTheTrueProjectorColumn) {
  ScratchDir dir("sim_phase");
  const auto r = run_facecap(
      {"sim", "scan", "--out", dir.path().string(), "--size", "320x256", "--target", "plane", "--phase-steps", "4"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto scan = structured_light::read_scan_frames(dir.path());
  // OpenCV's 42 Gray/white/black frames, then 4 column and 4 row phase steps.
  ASSERT_EQ(scan.images.size(), 42u + 4 + 4);
  ASSERT_EQ(scan.sequence.phase_column_steps(), 4);
  const int period = scan.sequence.phase_column_period();
  ASSERT_GT(period, 0);
  std::vector<cv::Mat> steps;
  for (int n = 0; n < 4; ++n) {
    const int i = scan.sequence.find(structured_light::PatternKind::phase_column, -1, false, n);
    ASSERT_GE(i, 0) << "phase column step " << n;
    cv::Mat f;
    scan.images[static_cast<std::size_t>(i)].convertTo(f, CV_64F);
    steps.push_back(f);
  }
  // The true projector column of every camera pixel on the card, from the true depth and rig.
  const Rig rig = read_rig_file(dir / "ground_truth/rig.yaml");
  const test::RangeProjectorSight sight(rig);
  const cv::Mat depth = read_image(dir / "ground_truth/depth.tiff");
  std::vector<double> phase_error;
  for (int y = 8; y < depth.rows - 8; y += 2)
    for (int x = 8; x < depth.cols - 8; x += 2) {
      const auto lit = sight.at(x, y, depth.at<float>(y, x));
      if (!lit) continue;
      // Step n shows 127.5 + 127.5 cos(phi - 2 pi n / 4): the four samples give phi by atan2.
      const double i0 = steps[0].at<double>(y, x), i1 = steps[1].at<double>(y, x);
      const double i2 = steps[2].at<double>(y, x), i3 = steps[3].at<double>(y, x);
      const double amplitude = 0.5 * std::hypot(i0 - i2, i1 - i3);
      if (amplitude < 10) continue;  // in the projector's shadow or off its field
      const double measured = std::atan2(i1 - i3, i0 - i2);
      const double truth = 2 * M_PI * lit->pixel.x() / period;
      phase_error.push_back(std::abs(std::remainder(measured - truth, 2 * M_PI)));
    }
  ASSERT_GT(phase_error.size(), 2000u);  // the card fills most of the view
  std::sort(phase_error.begin(), phase_error.end());
  const double median = phase_error[phase_error.size() / 2], p90 = phase_error[phase_error.size() * 9 / 10];
  std::printf("phase frames: %zu pixels, |phase - true| median %.3f rad, 90%% %.3f rad\n", phase_error.size(), median,
              p90);
  // Tolerances: a column off by half a projector pixel is 0.2 rad at period 16. Projector gamma
  // and blur bend the sinusoid (its harmonics ripple the 4-step phase a little) and noise adds a
  // few hundredths of a radian, so a median under a quarter pixel (0.1 rad) and a 90th percentile
  // under half a pixel show that every pixel sees the sinusoid of its true column.
  EXPECT_LT(median, 0.1);
  EXPECT_LT(p90, 0.2);
}

TEST(SimRecording, CalibrationCapturesHaveTheAgreedLayout) {
  ScratchDir dir("sim_calib");
  const auto r = run_facecap({"sim", "calib", "--out", dir.path().string(), "--size", "320x256", "--poses", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto manifest = nlohmann::json::parse(all_files(dir.path()).at("manifest.json"));
  EXPECT_EQ(manifest["format"], "facecap-calib-captures");
  EXPECT_EQ(manifest["version"], 1);
  ASSERT_EQ(manifest["poses"].size(), 2u);
  EXPECT_EQ(read_image(dir / "poses/000/photo.png").size(), cv::Size(320, 256));
  EXPECT_EQ(structured_light::read_scan_frames(dir / "poses/001/range").images.size(), 42u);
  const Rig rig = read_rig_file(dir / "ground_truth/rig.yaml");
  EXPECT_NEAR(rig.require("photo").model.fx(), 600.0, 1e-9);  // 2400 px at 1280 wide, scaled to 320
  EXPECT_TRUE(fs::exists(dir / "ground_truth/poses/001/board_pose.yaml"));
}

TEST(SimRecording, EveryBoardTypeIsRecorded) {
  ScratchDir dir("sim_boards");
  const std::vector<std::pair<std::string, std::string>> boards = {
      {"charuco", "type: charuco\nsquares_x: 7\nsquares_y: 5\nsquare_size: 0.035\nmarker_size: 0.026\ndictionary: DICT_6X6_250\n"},
      {"chessboard", "type: chessboard\nsquares_x: 10\nsquares_y: 7\nsquare_size: 0.025\n"},
      {"aprilgrid", "type: aprilgrid\ntag_cols: 6\ntag_rows: 5\ntag_size: 0.03\ntag_spacing: 0.3\ndictionary: tag36h11\n"}};
  for (const auto& [name, yaml] : boards) {
    test::write_text(dir / (name + ".yaml"), "%YAML:1.0\n---\n" + yaml);
    const auto r = run_facecap({"sim", "calib", "--out", (dir / name).string(), "--size", "320x256", "--poses", "1",
                                "--board", (dir / (name + ".yaml")).string()});
    ASSERT_EQ(r.exit_code, 0) << name << ": " << r.err;
    // The board is in the middle of the first pose: its photo there has both black and white.
    cv::Mat photo = read_image(dir / name / "poses/000/photo.png");
    double lo = 0, hi = 0;
    cv::minMaxLoc(photo.reshape(1)(cv::Rect(100, 80, 120, 96)), &lo, &hi);
    EXPECT_GT(hi - lo, 100) << name;
    EXPECT_NE(all_files(dir / name).at("board.yaml").find(name), std::string::npos) << name;
  }
}

TEST(SimRecording, BadFlagsAreUsageErrors) {
  ScratchDir dir("sim_bad");
  auto r = run_facecap({"sim", "scan", "--out", dir.path().string(), "--size", "12x"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--size"), std::string::npos);
  r = run_facecap({"sim", "scan", "--out", dir.path().string(), "--supersample", "0"});
  EXPECT_EQ(r.exit_code, 2);
  r = run_facecap({"sim", "scan", "--out", dir.path().string(), "--data", (dir / "nothing").string()});
  EXPECT_EQ(r.exit_code, 3) << r.err;  // the head scan is missing: bad input data
}

TEST(SimRecording, SessionHoldsEveryTakeWithChecksumsAndGroundTruth) {
  ScratchDir dir("sim_session");
  const auto r = run_facecap({"sim", "session", "--out", dir.path().string(), "--size", "160x128", "--poses", "1"}, 300);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const session::Session s = session::read_session(dir.path());
  ASSERT_EQ(s.takes.size(), 27u);  // the default plan: neutral, eleven base faces, fifteen visemes
  EXPECT_TRUE(s.remaining().empty());
  for (const auto& take : s.takes) EXPECT_EQ(take.counted()->number, 1) << take.name;
  EXPECT_EQ(s.manifest.plan_name, "default");
  EXPECT_FALSE(s.manifest.consent.empty());  // the default plan requires a consent reference
  ASSERT_TRUE(s.calibration_dir().has_value());
  EXPECT_EQ(s.devices["photo"]["uri"], "sim://rig");
  EXPECT_TRUE(session::verify_session(dir.path()).empty());
  // Recording into the finished session again resumes it: nothing is left to record, nothing changes.
  const std::string journal = read_file(dir / "journal.jsonl");
  ASSERT_EQ(run_facecap({"sim", "session", "--out", dir.path().string(), "--size", "160x128", "--poses", "1"}).exit_code, 0);
  EXPECT_TRUE(read_file(dir / "journal.jsonl") == journal);
  // Every take's scan holds what the scanner projects on a live range finder (Gray code, white and
  // black, then 8-step phase shifting on columns and rows), as a lab's range finder records it.
  const auto scan = structured_light::read_scan_frames(s.scan_path("viseme_ou"));
  EXPECT_EQ(scan.sequence.phase_column_steps(), 8);
  EXPECT_EQ(scan.sequence.phase_row_steps(), 8);
  EXPECT_EQ(scan.images.size(), 42u + 8 + 8);
  EXPECT_EQ(scan.images.front().size(), cv::Size(160, 128));
  const auto lm = nlohmann::json::parse(all_files(dir / "ground_truth/takes/neutral").at("landmarks.json"));
  ASSERT_EQ(lm["photo"]["points"].size(), 68u);
  // Per camera, which landmarks it can see: face on, the nose tip and eye corners are seen.
  ASSERT_EQ(lm["photo"]["visible"].size(), 68u);
  ASSERT_EQ(lm["scan"]["visible"].size(), 68u);
  for (int i : {30, 36, 39, 42, 45}) {
    EXPECT_TRUE(lm["photo"]["visible"][i].get<bool>()) << i;
    EXPECT_TRUE(lm["scan"]["visible"][i].get<bool>()) << i;
  }
  // The nose tip (iBUG 30) of the neutral sits at the subject distance (0.7 m) in front of the
  // photo camera, give or take the sway of a seated person (millimetres).
  EXPECT_NEAR(lm["photo"]["points"][30][2].get<double>(), 0.70, 0.01);
  const auto wr = nlohmann::json::parse(all_files(dir / "ground_truth/takes/brow_raise").at("wrinkles.json"));
  ASSERT_GE(wr["polylines"].size(), 4u);  // forehead lines
  EXPECT_EQ(wr["polylines"][0]["region"], "forehead");
  // The head moved between photo and scan: the two true surfaces differ, but by millimetres.
  const auto gt = all_files(dir / "ground_truth/takes/neutral");
  EXPECT_TRUE(gt.at("surface.ply") != gt.at("surface_scan.ply"));
}

}  // namespace
}  // namespace facecap
