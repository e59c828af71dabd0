#pragma once
// What the capture tests on the virtual rig share: the start of a quick-plan session, the rig file
// a lab would have for the virtual rig at a size, `facecap capture`'s arguments for the quick plan,
// and the files of the take attempts, to compare sessions byte for byte.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "facecap/core/file_io.h"
#include "facecap/core/rig.h"
#include "facecap/session/plan.h"
#include "facecap/session/session.h"
#include "facecap/session/session_store.h"
#include "facecap/sim/virtual_rig.h"
#include "test_support.h"

namespace facecap::test {

// A new session of the quick plan (fixtures/plans/quick.yaml).
inline session::SessionStart quick_session_start() {
  session::SessionStart start;
  start.subject = "S001";
  start.operator_name = "tester";
  start.plan_text = session::builtin_plan_text("quick");
  return start;
}

inline std::filesystem::path sim_rig_file(const std::filesystem::path& dir, int width, int height) {
  sim::SimOptions options;
  options.rig.set_camera_size(width, height);
  const std::filesystem::path path = dir / "rig.yaml";
  write_rig_file(sim::VirtualRig(options).rig(), path);
  return path;
}

// `facecap capture` of the quick plan from `uri` (both devices) into `session`.
inline std::vector<std::string> quick_capture_args(const std::filesystem::path& rig, const std::string& uri,
                                                   const std::filesystem::path& session) {
  return {"capture", "--plan", "quick", "--rig", rig.string(), "--camera", uri, "--rangefinder", uri,
          "--session", session.string(), "--subject", "S001", "--countdown", "0"};
}

// The lines of stderr that are facecap's error messages (the front end shows its prompts there too).
inline std::vector<std::string> error_lines(const ProcessResult& r) {
  std::vector<std::string> out = r.err_lines();
  std::erase_if(out, [](const std::string& line) { return line.rfind("facecap: error:", 0) != 0; });
  return out;
}

// Every committed attempt of `expected` is in `actual` with the same files, byte for byte.
inline void expect_same_take_files(const std::filesystem::path& expected, const std::filesystem::path& actual) {
  const session::Session e = session::read_session(expected), a = session::read_session(actual);
  int compared = 0;
  for (const session::TakeState& take : e.takes) {
    for (const session::AttemptRecord& attempt : take.attempts) {
      if (attempt.status != session::AttemptStatus::committed) continue;
      const session::TakeState* other = a.take(take.name);
      ASSERT_NE(other, nullptr) << take.name;
      const auto it = std::find_if(other->attempts.begin(), other->attempts.end(),
                                   [&](const session::AttemptRecord& r) { return r.number == attempt.number; });
      ASSERT_NE(it, other->attempts.end()) << take.name << " attempt " << attempt.number;
      ASSERT_EQ(it->files.size(), attempt.files.size()) << take.name << " attempt " << attempt.number;
      for (std::size_t i = 0; i < attempt.files.size(); ++i) {
        ASSERT_EQ(it->files[i].path, attempt.files[i].path);
        EXPECT_EQ(read_file(actual / it->files[i].path), read_file(expected / attempt.files[i].path))
            << attempt.files[i].path;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 0) << "no take file was compared";
}

}  // namespace facecap::test
