#pragma once
// `facecap capture` of the quick plan, unattended, as the GigE capture tests run it: the plan's
// four takes (kQuickTakes) must all be accepted at once, the session complete, and `session check`
// must pass. Call with ASSERT_NO_FATAL_FAILURE so that a failure stops the test.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "test_support.h"

namespace facecap::test {

inline const char* const kQuickTakes[] = {"neutral", "brow_raise", "mouth_open_wide", "eyes_close"};

inline void capture_quick_plan(const std::filesystem::path& rig_file, const std::string& camera,
                               const std::string& rangefinder, const std::filesystem::path& session) {
  const auto r = run_facecap({"--json", "capture", "--plan", "quick", "--rig", rig_file.string(), "--camera", camera,
                              "--rangefinder", rangefinder, "--session", session.string(), "--subject", "S001",
                              "--countdown", "0", "--yes"},
                             300);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["complete"].get<bool>());
  EXPECT_EQ(j["accepted"].size(), std::size(kQuickTakes));
  EXPECT_EQ(run_facecap({"session", "check", session.string()}).exit_code, 0);
}

}  // namespace facecap::test
