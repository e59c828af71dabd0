#pragma once
// Where things are in a session folder (docs/formats.md "Session directory"): the names the
// reader (session.h) and the writer (session_store.h) agree on.

#include <filesystem>
#include <string>
#include <vector>

namespace facecap::session {

struct Session;

inline constexpr const char* kManifestFile = "session.json";
inline constexpr const char* kPlanFile = "plan.yaml";
inline constexpr const char* kJournalFile = "journal.jsonl";
// Attempts and edits are written here first, then renamed into place once whole.
inline constexpr const char* kIncomingFolder = ".incoming";

// takes/NAME/attempt-N
std::string attempt_folder(const std::string& take, int number);
// edits/NAME/edit-N
std::string edit_folder(const std::string& take, int number);
// "calibration" (board captures at the start) or "calibration_end" (at the end).
bool is_calibration_name(const std::string& name);

// `path` when it is relative, '/'-separated and stays inside the session folder; else throws
// facecap::Error (malformed) naming `where`.
std::string session_relative_path(const std::string& path, const std::string& where);

// Folders an interrupted writer left behind: everything in .incoming/, and attempt and edit
// folders that no journal line names. The writer removes them when it opens the session.
std::vector<std::filesystem::path> uncommitted_leftovers(const Session& session);

}  // namespace facecap::session
