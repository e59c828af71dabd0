#pragma once
// Small plans and session starts for the capture tests: a plan of the takes a test names, so each
// test records only what it needs.

#include <string>
#include <vector>

#include "facecap/session/plan.h"
#include "facecap/session/session_store.h"

namespace facecap::session::fixtures {

// A plan (docs/formats.md "Capture plan") of `takes`, each keeping up to `max_attempts` attempts.
inline std::string plan_of(const std::vector<std::string>& takes, int max_attempts = 3) {
  std::string text = "format: facecap-plan\nversion: 1\nname: test\nentries:\n";
  for (const auto& t : takes)
    text += "  - take: " + t + "\n    prompt: {en: \"hold still\", ja: \"そのままでいてください\"}\n    facs: []\n" +
            "    captures: both\n    max_attempts: " + std::to_string(max_attempts) + "\n";
  return text;
}

// The crash tests' plan: the default plan's 27 takes, or its first `count` (0: all).
inline std::vector<std::string> crash_takes(std::size_t count = 0) {
  std::vector<std::string> takes = default_take_names();
  if (count > 0 && count < takes.size()) takes.resize(count);
  return takes;
}

// Scan frames per attempt the crash driver writes (beside a 1 MiB photo).
inline constexpr int kCrashScanFrames = 8;

// How many committed attempts the crash driver makes of the take at `place` in that plan: two at
// even places (then the operator marks the first as the one that counts), one elsewhere.
inline int crash_attempts_wanted(std::size_t place) { return place % 2 == 0 ? 2 : 1; }

inline SessionStart start_of(const std::vector<std::string>& takes, const std::string& subject = "s", int max_attempts = 3) {
  SessionStart start;
  start.subject = subject;
  start.operator_name = "tester";
  start.plan_text = plan_of(takes, max_attempts);
  return start;
}

}  // namespace facecap::session::fixtures
