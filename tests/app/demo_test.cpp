// facecap demo end to end on the virtual rig at a small size, and facecap session check on what
// it wrote. Slow: it renders a whole session (27 takes with 42-frame scans, 12 board poses) and
// builds its model.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "facecap/core/rig.h"
#include "test_support.h"

namespace facecap {
namespace {

using test::run_facecap;
using test::ScratchDir;

// The stage's first result in the demo's --json report.
const nlohmann::json& stage_result(const nlohmann::json& report, const std::string& starts_with) {
  for (const auto& stage : report["stages"])
    if (stage["stage"].get<std::string>().rfind(starts_with, 0) == 0) return stage["results"][0];
  throw std::runtime_error("no demo stage '" + starts_with + "'");
}

TEST(Demo, CapturesCalibratesBuildsAndSpeaks) {
  ScratchDir dir("demo");
  const auto r = run_facecap({"demo", "--out", dir.path().string(), "--size", "320x256", "--json"}, 1500);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  int done = 0;
  for (const auto& stage : j["stages"]) done += stage["status"] == "done";
  EXPECT_EQ(done, 7) << r.out;
  EXPECT_EQ(j["not_available"].get<int>(), 0);
  // Every take of the default plan is built; the model speaks for as long as its audio, to a frame.
  const auto& build = stage_result(j, "build the base-face model");
  EXPECT_EQ(build["takes"].size(), 27u);
  EXPECT_TRUE(build["skipped_takes"].empty());
  EXPECT_GE(build["wrinkle_regions"].get<int>(), 10);
  const auto& speech = stage_result(j, "write the lip-sync video");
  EXPECT_GT(speech["audio_s"].get<double>(), 1.0);
  EXPECT_NEAR(speech["video_s"].get<double>(), speech["audio_s"].get<double>(), 1.0 / speech["fps"].get<double>());

  // The rig the demo solved from the session's own board captures agrees with the virtual rig's
  // truth: 1 % on the focal length, 2 % of the image size on the principal point. A smoke check at
  // 320x256 on one seed; calibration's accuracy is judged by its own tests. (The principal point
  // is off by about 1.5 % of the image here, more than its reported sigma: a known open problem of
  // the joint rig solve on virtual-rig captures.)
  const Rig solved = read_rig_file(dir / "rig.yaml");
  const Rig truth = read_rig_file(dir.path() / "session" / "ground_truth" / "rig.yaml");
  ASSERT_EQ(solved.devices.size(), 3u);
  for (const char* name : {"photo", "range_camera", "range_projector"}) {
    const RigDevice& s = solved.require(name);
    const RigDevice& t = truth.require(name);
    EXPECT_NEAR(s.model.fx() / t.model.fx(), 1.0, 0.01) << name;
    EXPECT_NEAR(s.model.cx(), t.model.cx(), 0.02 * t.model.width()) << name;
    EXPECT_NEAR(s.model.cy(), t.model.cy(), 0.02 * t.model.height()) << name;
  }

  // session check: sound as written; one changed byte in a committed photo is found (exit 1).
  const std::string session = (dir / "session").string();
  const auto sound = run_facecap({"session", "check", session});
  EXPECT_EQ(sound.exit_code, 0) << sound.err;
  const auto photo = dir.path() / "session" / "takes" / "brow_raise" / "attempt-1" / "photo.png";
  ASSERT_TRUE(std::filesystem::exists(photo));
  {
    std::fstream f(photo, std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(-20, std::ios::end);
    char c = 0;
    f.read(&c, 1);
    f.seekp(-20, std::ios::end);
    c = static_cast<char>(c ^ 0x5a);
    f.write(&c, 1);
  }
  const auto damaged = run_facecap({"session", "check", session});
  EXPECT_EQ(damaged.exit_code, 1);
  ASSERT_EQ(damaged.err_lines().size(), 1u) << damaged.err;
  EXPECT_NE(damaged.err.find("brow_raise"), std::string::npos) << damaged.err;
  // With --json: one object, the result (the problem list) with ok false and the error beside it.
  const auto json = run_facecap({"--json", "session", "check", session});
  EXPECT_EQ(json.exit_code, 1);
  const auto check = nlohmann::json::parse(json.out);  // fails on a second object
  EXPECT_EQ(check["ok"], false);
  EXPECT_EQ(check["error"]["kind"], "check_failed");
  EXPECT_EQ(check["error"]["exit_code"], 1);
  EXPECT_EQ(check["sound"], false);
  ASSERT_FALSE(check["problems"].empty());
  EXPECT_NE(check["problems"][0].get<std::string>().find("brow_raise"), std::string::npos) << json.out;
}

TEST(SessionCheck, MissingSessionExitsThree) {
  const auto r = run_facecap({"session", "check", "/nonexistent/session"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.err_lines().size(), 1u) << r.err;
  const auto j = nlohmann::json::parse(run_facecap({"--json", "session", "check", "/nonexistent/session"}).out);
  EXPECT_EQ(j["error"]["kind"], "file_not_found");
}

}  // namespace
}  // namespace facecap
