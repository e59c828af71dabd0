#pragma once
// What `facecap build --list-stages --json` says a session's build consists of (docs/formats.md,
// "Build stages"): the neutral, the takes built against it, and the takes it leaves out.

#include <filesystem>
#include <string>
#include <vector>

namespace facecap::batch {

struct StageList {
  std::string session;             // the session folder as the build names it
  std::string neutral;             // the neutral take's name
  std::vector<std::string> takes;  // every other take that becomes a face, one stage each
  std::vector<std::string> skipped;
};

// The list from the command's JSON. Throws facecap::Error (malformed) naming `subject`.
StageList parse_stage_list(const std::string& json_text, const std::string& subject);

// Runs `facecap build --session SESSION --out MODEL --list-stages --json` with the given
// executable. Throws facecap::Error: the command's own error (kind from its exit code, its line).
StageList list_stages(const std::string& facecap, const std::filesystem::path& session,
                      const std::filesystem::path& model);

}  // namespace facecap::batch
