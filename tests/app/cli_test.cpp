// The executable's contract (docs/cli.md, docs/errors.md): exit codes, one line on stderr, --json on stdout.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "facecap/core/rig.h"
#include "test_support.h"

namespace facecap {
namespace {

using test::run_facecap;
using test::ScratchDir;

TEST(Cli, HelpListsWorkingCommands) {
  const auto r = run_facecap({"--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("rig"), std::string::npos);
  EXPECT_NE(r.out.find("demo"), std::string::npos);
  const auto sub = run_facecap({"rig", "show", "--help"});
  EXPECT_EQ(sub.exit_code, 0);
  EXPECT_NE(sub.out.find("RIG.yaml"), std::string::npos);
}

TEST(Cli, UsageErrorsExitTwoWithOneLine) {
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {}, {"frobnicate"}, {"rig"}, {"rig", "show"}, {"rig", "show", "a.yaml", "--no-such-flag"}}) {
    const auto r = run_facecap(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.err_lines().size(), 1u) << r.err;
    EXPECT_EQ(r.out, "");
  }
}

TEST(Cli, RigShowMissingFileExitsThreeNamingIt) {
  const auto r = run_facecap({"rig", "show", "/nonexistent/where/rig.yaml"});
  EXPECT_EQ(r.exit_code, 3);
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_NE(r.err.find("/nonexistent/where/rig.yaml"), std::string::npos);
}

TEST(Cli, RigShowVersion99ExitsThree) {
  ScratchDir dir("cli-v99");
  test::write_text(dir / "v99.yaml", "%YAML:1.0\n---\nformat: facecap-rig\nversion: 99\ndevices: []\n");
  const auto r = run_facecap({"rig", "show", (dir / "v99.yaml").string()});
  EXPECT_EQ(r.exit_code, 3);
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_NE(r.err.find("v99.yaml"), std::string::npos);
  EXPECT_NE(r.err.find("version 99"), std::string::npos) << r.err;
}

// A rig written by OpenCV's own cv::FileStorage in the layout of docs/formats.md is shown right.
TEST(Cli, RigShowPrintsAnOpenCvWrittenRig) {
  ScratchDir dir("cli-show");
  const std::string path = (dir / "rig.yaml").string();
  {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    fs << "format" << "facecap-rig" << "version" << 1 << "devices" << "[";
    fs << "{" << "name" << "photo" << "kind" << "camera" << "image_width" << 1280 << "image_height" << 1024
       << "camera_matrix" << cv::Mat(cv::Matx33d(2412.25, 0, 640.5, 0, 2410.75, 512.25, 0, 0, 1))
       << "distortion_coefficients" << cv::Mat(cv::Matx<double, 1, 5>(-0.05, 0.1, 0, 0, 0))
       << "rig_from_device" << cv::Mat(cv::Matx44d::eye()) << "}";
    fs << "{" << "name" << "range_projector" << "kind" << "projector" << "image_width" << 1024 << "image_height" << 768
       << "camera_matrix" << cv::Mat(cv::Matx33d(1900, 0, 511.5, 0, 1900, 700, 0, 0, 1))
       << "distortion_coefficients" << cv::Mat(cv::Matx<double, 1, 5>(0, 0, 0, 0, 0))
       << "rig_from_device" << cv::Mat(cv::Matx44d(1, 0, 0, 0.25, 0, 1, 0, 0, 0, 0, 1, 0.01, 0, 0, 0, 1)) << "}";
    fs << "]";
  }
  const auto human = run_facecap({"rig", "show", path});
  EXPECT_EQ(human.exit_code, 0) << human.err;
  EXPECT_NE(human.out.find("photo (camera, 1280x1024 px)"), std::string::npos) << human.out;
  EXPECT_NE(human.out.find("fx 2412.25"), std::string::npos) << human.out;
  EXPECT_NE(human.out.find("range_projector (projector, 1024x768 px)"), std::string::npos);
  EXPECT_NE(human.out.find("250.0, 0.0, 10.0 mm"), std::string::npos) << human.out;

  const auto json = run_facecap({"rig", "show", path, "--json"});
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const auto j = nlohmann::json::parse(json.out);  // exactly one object: parse fails on trailing text
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j["ok"], true);
  ASSERT_EQ(j["devices"].size(), 2u);
  EXPECT_DOUBLE_EQ(j["devices"][0]["fx"].get<double>(), 2412.25);
  EXPECT_DOUBLE_EQ(j["devices"][1]["rig_from_device"]["translation_m"][0].get<double>(), 0.25);
  EXPECT_EQ(j["devices"][1]["kind"], "projector");
}

TEST(Cli, JsonErrorsAreOneObjectOnStdoutAndOneLineOnStderr) {
  const auto r = run_facecap({"--json", "rig", "show", "/nonexistent.yaml"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.err_lines().size(), 1u);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["ok"], false);
  EXPECT_EQ(j["error"]["kind"], "file_not_found");
  EXPECT_EQ(j["error"]["exit_code"], 3);
}

// Every command, failing in a way of its own, with --json: stdout is exactly one object (parse
// fails on trailing text such as a second object), with ok false, the error's kind, and an
// exit_code that is the process's own; stderr has the one error line.
TEST(Cli, EveryFailingCommandPrintsOneJsonObjectWhoseExitCodeIsTheProcesss) {
  ScratchDir dir("cli-json-failures");
  test::write_text(dir / "rig.yaml", "%YAML:1.0\n---\nformat: facecap-rig\nversion: 1\ndevices: []\n");
  test::write_text(dir / "board.yaml", "%YAML:1.0\n---\ntype: circles\nsquares_x: 5\n");
  const std::string missing = (dir / "missing").string();
  const std::string rig = (dir / "rig.yaml").string(), board = (dir / "board.yaml").string();
  const std::string out = (dir / "out").string();
  struct Case {
    std::vector<std::string> args;
    std::string kind;
  };
  const std::vector<Case> cases = {
      {{"frobnicate"}, "usage"},
      {{"rig", "show", missing + ".yaml"}, "file_not_found"},
      {{"session", "check", missing}, "file_not_found"},
      {{"devices", "--no-such-flag"}, "usage"},
      {{"snap", "--camera", "nosuchbackend://x", "--out", out + ".png"}, "device_not_found"},
      {{"blend", "--model", missing, "--method", "rgb", "--out", out + ".png"}, "file_not_found"},
      {{"blend", "--model", missing, "--out", out + ".bmpx"}, "usage"},
      {{"decode", "--patterns", missing, "--projector", "64x64", "--out", out}, "file_not_found"},
      {{"scan", "--rangefinder", "replay://" + missing, "--rig", rig, "--out", out}, "malformed"},
      {{"scan", "--rig", rig, "--out", out}, "usage"},
      {{"board", "render", "--board", board, "--out", out + ".png"}, "malformed"},
      {{"calib", "camera", "--board", board, "--out", out + ".yaml", missing}, "malformed"},
      {{"calib", "rig", "--board", board, "--captures", missing, "--out", out + ".yaml"}, "malformed"},
      {{"calib", "check", "--rig", missing, "--captures", missing}, "file_not_found"},
      {{"sim", "scan", "--out", out, "--size", "4x4"}, "usage"},
      {{"sim", "model", "--out", out, "--texture-size", "3"}, "usage"},
      {{"demo", "--out", out, "--size", "4x4"}, "usage"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = c.args;
    args.push_back("--json");
    const auto r = run_facecap(args);
    std::string line;
    for (const auto& a : c.args) line += a + " ";
    nlohmann::json j;
    ASSERT_NO_THROW(j = nlohmann::json::parse(r.out)) << line << "\n" << r.out;
    ASSERT_TRUE(j.is_object()) << line;
    EXPECT_EQ(j["ok"], false) << line;
    EXPECT_EQ(j["error"]["kind"], c.kind) << line << r.err;
    EXPECT_NE(r.exit_code, 0) << line;
    EXPECT_EQ(j["error"]["exit_code"], r.exit_code) << line;
    // One error line (the demo's stage logs may come before it).
    int error_lines = 0;
    for (const auto& l : r.err_lines()) error_lines += l.rfind("facecap: error: ", 0) == 0;
    EXPECT_EQ(error_lines, 1) << line << r.err;
  }
}

}  // namespace
}  // namespace facecap
