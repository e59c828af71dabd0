#pragma once
// A capture session on disk, version 2 (docs/formats.md "Session directory"), and the reader every
// later stage (fusion, batch) uses: which attempt of each take counts, its photo and scan, the
// operator's edits of a take, the calibration captures.
//
//   SESSION/session.json                  manifest, written once: subject, operator, consent, rig
//                                         file and hash, the plan's name and hash
//   SESSION/plan.yaml                     the plan the session follows (session/plan.h), a copy
//   SESSION/journal.jsonl                 append-only, the truth: attempts, marks, edits, devices,
//                                         calibration captures (session_journal.h)
//   SESSION/takes/NAME/attempt-N/         a committed attempt: photo.png, scan/ (a raw scan folder)
//   SESSION/edits/NAME/edit-N/FILE        an operator's correction of take NAME (landmarks, ...)
//   SESSION/calibration/                  board captures at the start (facecap-calib-captures)
//   SESSION/calibration_end/              board captures at the end, a check of the first
//
// The writer is session_store.h. Nothing is in the session until its journal line is: a folder
// without one is the leftover of an interrupted attempt, which the writer removes on opening.

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "facecap/session/file_digest.h"
#include "facecap/session/plan.h"

namespace facecap::session {

struct SessionManifest {
  static constexpr int kVersion = 2;
  std::string subject;
  std::string operator_name;
  std::string consent;             // the subject's consent reference; empty when the plan needs none
  std::string rig_file;            // the rig file the session was recorded with; empty for none
  std::string rig_sha256;
  std::string plan_name;
  std::string plan_sha256;         // of SESSION/plan.yaml
};

enum class AttemptStatus { committed, failed };

struct AttemptRecord {
  std::string take;
  int number = 0;  // 1, 2, ... per take, in the order they were made
  AttemptStatus status = AttemptStatus::committed;
  std::string folder;               // takes/NAME/attempt-N (committed attempts)
  std::vector<FileDigest> files;    // every file of the folder, sorted by path
  std::map<std::string, double> qa; // QA figures by name, as the flow measured them
  std::string failure;              // why a failed attempt failed
};

struct TakeState {
  std::string name;
  std::vector<AttemptRecord> attempts;  // every attempt, committed or failed, in order
  std::optional<int> marked;            // the attempt the operator marked as the one that counts
  std::vector<int> rejected;            // attempts the operator rejected (skipped): they never count

  // The operator's mark, else the latest committed attempt not rejected; null when there is none.
  const AttemptRecord* counted() const;
  int committed_count() const;
  int next_attempt_number() const;
};

struct EditRecord {
  std::string take;
  std::string file;    // the edit's file name ("landmarks.json")
  std::string source;  // where it came from ("console", "file:PATH")
  FileDigest digest;   // its path is edits/NAME/edit-N/FILE
};

struct CalibrationRecord {
  std::string name;  // "calibration" (the start's) or "calibration_end"
  std::vector<FileDigest> files;
};

struct Session {
  std::filesystem::path dir;
  SessionManifest manifest;
  Plan plan;
  std::vector<TakeState> takes;               // one per take of the plan, in plan order
  std::vector<EditRecord> edits;              // every edit, in order
  std::vector<CalibrationRecord> calibrations;
  nlohmann::json devices = nlohmann::json::object();  // the devices and settings last recorded

  const TakeState* take(const std::string& name) const;
  const AttemptRecord* counted(const std::string& take) const;
  // Absolute paths of the counted attempt's photo and raw scan folder. Throws facecap::Error
  // (file_not_found) when the take has no committed attempt.
  std::filesystem::path photo_path(const std::string& take) const;
  std::filesystem::path scan_path(const std::string& take) const;
  // The latest edit of each file of a take (file name -> absolute path).
  std::map<std::string, std::filesystem::path> edits_for(const std::string& take) const;
  // Absolute path of calibration captures by name, or nothing when they were not committed.
  std::optional<std::filesystem::path> calibration_dir(const std::string& name = "calibration") const;
  // The plan's takes without a counted attempt, in plan order: what a resumed session records.
  std::vector<std::string> remaining() const;
};

// session.json's text for a manifest.
std::string format_session_manifest(const SessionManifest& manifest);

// Reads a session: manifest, plan copy, journal. A torn last journal line is ignored. Throws
// facecap::Error: file_not_found (no session.json), unsupported_version (another format or
// version, version 1 included), malformed (naming the key), inconsistent (the plan copy differs
// from its hash, a damaged journal line before the last).
Session read_session(const std::filesystem::path& dir);

// Applies one journal entry to `session`. Throws facecap::Error (malformed, naming `where`) for an
// entry that does not fit: an unknown take, attempt numbers out of order, a mark of an attempt that
// is not committed.
void apply_journal_entry(Session& session, const nlohmann::json& entry, const std::string& where);

struct SessionCheck {
  Session session;                    // what the journal's good lines say
  std::vector<std::string> problems;  // empty when the session is sound
  std::size_t files_checked = 0;
  int journal_entries = 0;
  bool torn_tail = false;             // an interrupted append was ignored (not a problem)
  int leftovers = 0;                  // folders of interrupted attempts (not a problem)
};

// Everything `facecap session check` verifies: the manifest and plan copy, every journal line
// (checksum, order, what it names), every file of every committed attempt, calibration and edit
// (size and SHA-256), and no unlisted file inside a committed attempt. Throws facecap::Error
// (file_not_found, unsupported_version, malformed) when DIR is not a readable session at all.
SessionCheck check_session(const std::filesystem::path& dir);
std::vector<std::string> verify_session(const std::filesystem::path& dir);

}  // namespace facecap::session
