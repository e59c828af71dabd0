// facecap devices and facecap snap: output contract and exit codes without hardware.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "facecap/core/image_io.h"
#include "test_support.h"

namespace facecap {
namespace {

using test::run_facecap;

TEST(DevicesCommand, ListsEveryBackendAndOneJsonObject) {
  const auto r = run_facecap({"devices", "--json"}, 60);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);  // exactly one object: parse fails on anything else
  EXPECT_EQ(j.at("ok"), true);
  EXPECT_TRUE(j.at("devices").is_array());
  std::vector<std::string> backends = j.at("backends").get<std::vector<std::string>>();
  for (const char* b : {"aravis", "libcamera", "replay", "v4l2"})
    EXPECT_NE(std::find(backends.begin(), backends.end(), b), backends.end()) << b;
  for (const auto& d : j.at("devices")) EXPECT_NE(d.at("uri").get<std::string>().find("://"), std::string::npos);
}

TEST(SnapCommand, HelpNamesItsFlagsAndMissingFlagsAreUsage) {
  const auto help = run_facecap({"snap", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  for (const char* flag : {"--camera", "--out", "--exposure-us", "--timeout-ms"})
    EXPECT_NE(help.out.find(flag), std::string::npos) << flag;
  const auto r = run_facecap({"snap", "--out", "x.png"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err_lines().size(), 1u) << r.err;
  const auto bad = run_facecap({"snap", "--camera", "not a uri", "--out", "x.png"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.err_lines().size(), 1u) << bad.err;
}

TEST(SnapCommand, DeviceErrorsExitFourAndLeaveNoFile) {
  FACECAP_SKIP_WITHOUT_SHARED_DATA("structured_light/procam-graycode/capture_0");
  test::ScratchDir dir("snap-cli");
  const auto frames = test::shared_data() / "structured_light/procam-graycode/capture_0";
  // A replay cannot change its recorded exposure: an unsupported setting, exit 4.
  const auto r = run_facecap({"snap", "--camera", "replay://" + frames.string(), "--out", (dir / "x.png").string(),
                              "--exposure-us", "1000"});
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));
  const auto missing = run_facecap({"snap", "--camera", "v4l2:///dev/video-none", "--out", (dir / "x.png").string()});
  EXPECT_EQ(missing.exit_code, 4);
  EXPECT_NE(missing.err.find("v4l2:///dev/video-none"), std::string::npos);
  // And a good one: the first frame of the real sequence, pixel for pixel.
  const auto ok = run_facecap({"snap", "--camera", "replay://" + frames.string(), "--out", (dir / "y.png").string()});
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_EQ(cv::norm(read_image(dir / "y.png"), read_image(frames / "graycode_00.png"), cv::NORM_INF), 0);
}

}  // namespace
}  // namespace facecap
