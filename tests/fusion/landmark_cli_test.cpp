// facecap landmarks end to end (app/commands/landmarks.cpp): on a virtual-rig photo it writes what
// the library finds, an operator's file overrides it, and bad input exits with one line naming the
// photo or file (docs/errors.md).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "facecap/core/image_io.h"
#include "facecap/fusion/landmark_files.h"
#include "rig_shots.h"
#include "test_support.h"

namespace facecap::fusion {
namespace {
namespace fs = std::filesystem;
using test::run_facecap;

class LandmarksCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::ScratchDir("landmarks-cli");
    photo_ = new cv::Mat(test::render_rig_shots(320, 256, {"neutral"}).front().photo);
    write_image(path("face.png"), *photo_);
    write_image(path("blank.png"), cv::Mat(256, 320, CV_8UC3, cv::Scalar::all(90)));
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete photo_;
  }
  static std::string path(const std::string& name) { return (dir_->path() / name).string(); }
  static test::ScratchDir* dir_;
  static cv::Mat* photo_;
};
test::ScratchDir* LandmarksCli::dir_ = nullptr;
cv::Mat* LandmarksCli::photo_ = nullptr;

TEST_F(LandmarksCli, WritesTheDetectorsPointsAndTheirPicture) {
  const auto r = run_facecap(
      {"--json", "landmarks", "--photo", path("face.png"), "--out", path("found.json"), "--draw", path("found.png")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j.at("ok").get<bool>());
  ASSERT_EQ(j.at("points").size(), 68u);
  EXPECT_EQ(j.at("face_box").size(), 4u);
  const LandmarkOverrides written = read_landmark_file(path("found.json"));
  for (int i = 0; i < 68; ++i) {
    EXPECT_EQ(j.at("sources")[i], "detector");
    EXPECT_DOUBLE_EQ(written[i]->x, j.at("points")[i][0].get<double>());
    EXPECT_DOUBLE_EQ(written[i]->y, j.at("points")[i][1].get<double>());
    // Inside the photo, where a face is.
    EXPECT_GT(written[i]->x, 0);
    EXPECT_LT(written[i]->x, 320);
  }
  const cv::Mat drawn = read_image(path("found.png"));
  ASSERT_EQ(drawn.size(), photo_->size());
  EXPECT_GT(cv::norm(drawn, *photo_, cv::NORM_L1), 0.0);  // the marks are drawn on it
}

TEST_F(LandmarksCli, AnOperatorsFileOverridesEveryPointItGives) {
  std::string pts = "version: 1\nn_points: 68\n{\n";
  for (int i = 0; i < 68; ++i) pts += std::to_string(100 + i) + " " + std::to_string(50 + i) + "\n";
  test::write_text(dir_->path() / "full.pts", pts + "}\n");
  // Every point given: no face needs to be found, so even the blank photo works.
  const auto r = run_facecap({"--json", "landmarks", "--photo", path("blank.png"), "--landmarks", path("full.pts"),
                              "--out", path("copy.pts")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j.at("face_box").is_null());
  for (int i = 0; i < 68; ++i) {
    EXPECT_EQ(j.at("sources")[i], "operator");
    EXPECT_DOUBLE_EQ(j.at("points")[i][0].get<double>(), 99 + i);  // 1-based in the file
  }
  const LandmarkOverrides copy = read_pts(path("copy.pts"));
  for (int i = 0; i < 68; ++i) EXPECT_EQ(*copy[i], cv::Point2d(99 + i, 49 + i)) << i;
}

TEST_F(LandmarksCli, APhotoWithNoFaceExits3SayingToGiveALandmarksFile) {
  const auto r = run_facecap({"landmarks", "--photo", path("blank.png")});
  EXPECT_EQ(r.exit_code, 3);
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_NE(r.err.find(path("blank.png")), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no face found"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("landmarks"), std::string::npos) << r.err;
}

TEST_F(LandmarksCli, ALandmarksFileWithTheWrongPointCountExits3NamingIt) {
  test::write_text(dir_->path() / "short.pts", "version: 1\nn_points: 2\n{\n1 2\n3 4\n}\n");
  const auto r = run_facecap({"landmarks", "--photo", path("face.png"), "--landmarks", path("short.pts")});
  EXPECT_EQ(r.exit_code, 3);
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_NE(r.err.find(path("short.pts") + ": "), std::string::npos) << r.err;
}

TEST_F(LandmarksCli, BadFlagsExit2AndAMissingPhotoExits3) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"landmarks"}, {"landmarks", "--photo", path("face.png"), "--out", path("x.txt")},
        {"landmarks", "--photo", path("face.png"), "--draw", path("x.jpg")}}) {
    const auto r = run_facecap(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.err_lines().size(), 1u) << r.err;
  }
  const auto r = run_facecap({"landmarks", "--photo", path("missing.png")});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find(path("missing.png")), std::string::npos) << r.err;
}

}  // namespace
}  // namespace facecap::fusion
