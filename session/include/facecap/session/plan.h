#pragma once
// Capture plans (docs/formats.md "Capture plan"): the takes of a session in order, each with the
// operator's prompt in English and Japanese, its FACS action units, what it captures, how many
// attempts may be kept and the QA thresholds that apply; optionally board captures before the
// first take and after the last, so that a session carries its own calibration and a check of it.
//
// A plan is YAML read with yaml-cpp, which keeps line numbers: every error names the file and the
// line, then the entry and key that are wrong. The shipped plans (fixtures/plans/) are built into
// the library, so the program needs no file beside it to record a default session.

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace facecap::session {

enum class CaptureKind { photo, scan, both };
std::string_view to_string(CaptureKind kind);

// The QA threshold keys a plan may set (docs/formats.md lists their units). They are read and
// checked here; the capture flow's QA applies them.
struct QaThresholdKey {
  std::string_view name;
  double min;  // the smallest and largest value that makes sense
  double max;
};
const std::vector<QaThresholdKey>& qa_threshold_keys();

// Board captures at the start or the end of a session: `poses` poses of the calibration board.
struct PlanBoardCaptures {
  int poses = 0;
  int line = 0;  // where the plan file says so (1-based), for later messages
};

struct PlanTake {
  std::string name;  // a canonical expression name (blend/expressions.h)
  std::string prompt_en;
  std::string prompt_ja;
  std::vector<std::string> facs;  // "AU9", "AU1", ...; empty for visemes
  CaptureKind captures = CaptureKind::both;
  int max_attempts = 3;                 // committed attempts the session may keep of this take
  std::map<std::string, double> qa;     // threshold key -> value, the plan's defaults merged in
  int line = 0;
};

struct Plan {
  static constexpr int kVersion = 1;
  std::string name;
  bool requires_consent = false;  // a session of it must record the subject's consent reference
  std::optional<PlanBoardCaptures> board_start;
  std::optional<PlanBoardCaptures> board_end;
  std::vector<PlanTake> takes;

  const PlanTake* find(const std::string& name) const;
  std::vector<std::string> take_names() const;
};

// Parses a plan. `source` names it in errors ("PLAN.yaml"). Throws facecap::Error: malformed
// ("PLAN.yaml:12: take 3 'brow_rase': not a canonical expression name ..."), unsupported_version.
Plan parse_plan(const std::string& text, const std::string& source);
// Reads a plan file. Throws as parse_plan, and file_not_found.
Plan read_plan(const std::filesystem::path& path);

// The plans shipped in fixtures/plans/ and built in: "default", "japanese_visemes", "quick".
std::vector<std::string> builtin_plan_names();
// The text of a built-in plan. Throws facecap::Error (usage) for another name.
const std::string& builtin_plan_text(const std::string& name);
Plan builtin_plan(const std::string& name);

// The canonical takes of a full session in order (the default plan's): the neutral, the eleven
// base faces in their fixed order, then the fifteen visemes.
std::vector<std::string> default_take_names();

}  // namespace facecap::session
