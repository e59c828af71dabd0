// The calib commands from the outside: results on real photos, and bad input giving exit 3 with
// one line naming the file.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "facecap/core/file_io.h"
#include "facecap/core/rig.h"
#include "test_support.h"

namespace facecap::calib {
namespace {

namespace fs = std::filesystem;

const char* kCharuco = "%YAML:1.0\n---\ntype: charuco\nsquares_x: 5\nsquares_y: 7\nsquare_size: 0.04\nmarker_size: 0.02\ndictionary: DICT_6X6_250\n";

std::vector<std::string> charuco_photos() {
  std::vector<std::string> out;
  for (int i = 0; i < 4; ++i)
    out.push_back((test::shared_data() / ("calibration/opencv-charuco/img_0" + std::to_string(i) + ".jpg")).string());
  return out;
}

TEST(CalibCameraCommand, WritesARigFileWithUncertainties) {
  FACECAP_SKIP_WITHOUT_SHARED_DATA("calibration/opencv-charuco");
  test::ScratchDir dir("calib_camera_cli");
  test::write_text(dir / "board.yaml", kCharuco);
  std::vector<std::string> args = {"--json", "calib", "camera", "--board", (dir / "board.yaml").string(), "--out",
                                   (dir / "rig.yaml").string(), "--name", "photo", "--report",
                                   (dir / "report").string()};
  for (const auto& p : charuco_photos()) args.push_back(p);
  const auto r = test::run_facecap(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["intrinsics"]["fx"].get<double>(), 452.51, 0.02 * 452.51);  // OpenCV's reference, 2 %
  EXPECT_EQ(j["views"].size(), 4u);
  const Rig rig = read_rig_file(dir / "rig.yaml");
  const RigDevice& photo = rig.require("photo");
  ASSERT_TRUE(photo.params_stddev.has_value());
  EXPECT_GT((*photo.params_stddev)[0], 0);  // four views leave fx a few px uncertain
  EXPECT_NEAR(photo.model.fx(), j["intrinsics"]["fx"].get<double>(), 1e-9);
  // The report is one page with its pictures inline.
  const std::string html = read_file(dir / "report" / "report.html");
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_NE(html.find("photo"), std::string::npos);
}

TEST(CalibCameraCommand, BadInputExitsThreeNamingTheFile) {
  FACECAP_SKIP_WITHOUT_SHARED_DATA("calibration/opencv-charuco");
  FACECAP_SKIP_WITHOUT_SHARED_DATA("structured_light/procam-graycode");
  test::ScratchDir dir("calib_camera_bad");
  test::write_text(dir / "board.yaml", kCharuco);
  const std::string board = (dir / "board.yaml").string();
  // A photo without the board among the views.
  auto photos = charuco_photos();
  const std::string no_board = (test::shared_data() / "calibration/opencv-charuco/gboriginal.jpg").string();
  photos.push_back(no_board);
  std::vector<std::string> args = {"calib", "camera", "--board", board, "--out", (dir / "rig.yaml").string()};
  args.insert(args.end(), photos.begin(), photos.end());
  auto r = test::run_facecap(args);
  EXPECT_EQ(r.exit_code, 3);
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_NE(r.err.find("gboriginal.jpg"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "rig.yaml"));  // nothing written on failure

  // Images of mixed sizes: the procam white frame is 1280x1024, the ChArUco photos 640x480.
  const std::string big = (test::shared_data() / "structured_light/procam-graycode/capture_0/graycode_40.png").string();
  args = {"calib", "camera", "--board", board, "--out", (dir / "rig.yaml").string()};
  for (const auto& p : charuco_photos()) args.push_back(p);
  args.push_back(big);
  r = test::run_facecap(args);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("graycode_40.png"), std::string::npos) << r.err;

  // A board file with a wrong type.
  test::write_text(dir / "wrong.yaml", "%YAML:1.0\n---\ntype: circles\nsquares_x: 5\n");
  r = test::run_facecap({"calib", "camera", "--board", (dir / "wrong.yaml").string(), "--out",
                         (dir / "rig.yaml").string(), charuco_photos()[0]});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("wrong.yaml"), std::string::npos) << r.err;
}

// A captures folder where one pose's scan lacks its patterns (procam capture_1 keeps only the
// white and black frames): exit 3 naming that pose's folder.
TEST(CalibRigCommand, MissingPatternsExitThreeNamingTheFolder) {
  FACECAP_SKIP_WITHOUT_SHARED_DATA("structured_light/procam-graycode");
  test::ScratchDir dir("calib_rig_missing");
  const fs::path procam = test::shared_data() / "structured_light/procam-graycode";
  test::write_text(dir / "board.yaml", "%YAML:1.0\n---\ntype: chessboard\nsquares_x: 10\nsquares_y: 8\nsquare_size: 0.075\n");
  test::write_text(dir / "manifest.json",
                   R"({"format": "facecap-calib-captures", "version": 1, "board": "board.yaml", "poses": ["000", "001"]})");
  for (int p = 0; p < 2; ++p) {
    const fs::path pose = dir.path() / "poses" / ("00" + std::to_string(p));
    fs::create_directories(pose);
    fs::create_symlink(procam / ("capture_" + std::to_string(p)) / "graycode_40.png", pose / "photo.png");
    fs::create_directory_symlink(fs::absolute(procam / ("capture_" + std::to_string(p))), pose / "range");
  }
  auto r = test::run_facecap({"calib", "rig", "--board", (dir / "board.yaml").string(), "--captures",
                              dir.path().string(), "--out", (dir / "rig.yaml").string()});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_NE(r.err.find("poses/001/range"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "rig.yaml"));

  // A manifest of another version is refused.
  test::write_text(dir / "manifest.json", R"({"format": "facecap-calib-captures", "version": 7, "poses": ["000"]})");
  r = test::run_facecap({"calib", "rig", "--board", (dir / "board.yaml").string(), "--captures", dir.path().string(),
                         "--out", (dir / "rig.yaml").string()});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("manifest.json"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace facecap::calib
