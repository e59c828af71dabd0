#pragma once
// Writes a session crash-safely (docs/formats.md "Session directory"; the layout is session.h's).
//
// An attempt of a take is written into SESSION/.incoming/, every file and folder of it flushed to
// disk, renamed into place as takes/NAME/attempt-N, the folder above flushed, and only then named
// by a line appended to the journal (session_journal.h). So a crash at any instant leaves every
// committed attempt whole and nothing half-written that a reader would take for committed; opening
// the session again removes what an interrupted attempt left. Retakes keep the earlier attempts;
// the latest committed one counts unless the operator marks another. Operator corrections (edits)
// go the same way into edits/NAME/edit-N/, outside the checksummed attempts.
//
// Threads: one store per session folder, used from one thread at a time. Two processes must not
// write one session at once (nothing here stops them).

#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "facecap/session/session.h"
#include "facecap/session/session_journal.h"

namespace facecap::session {

// What a new session records in its manifest.
struct SessionStart {
  std::string subject;        // the subject id (a path-safe name, path_names.h)
  std::string operator_name;  // who ran the session (path-safe too: it reaches logs and reports)
  std::string consent;        // the subject's consent reference (`--consent ID`); required by some plans
  std::filesystem::path rig_file;  // the rig file recorded with, or empty
  std::string plan_text;      // the plan's YAML (plan.h), copied into the session as plan.yaml
  std::string plan_source = "plan.yaml";  // names the plan in errors
};

// An attempt being written: its files go under `dir` until commit_attempt or fail_attempt.
struct PendingAttempt {
  std::string take;
  int number = 0;
  std::filesystem::path dir;
};

class SessionStore {
 public:
  // Creates the session (manifest, plan copy) or resumes it: with an existing session.json the
  // subject and the plan must be the same. Removes leftovers of interrupted attempts. Throws
  // facecap::Error: usage (a name that is not path-safe, a missing consent the plan requires),
  // inconsistent (another subject or plan), read_session's kinds, io.
  SessionStore(const std::filesystem::path& dir, const SessionStart& start);
  // Opens an existing session to add to it (marks, edits). Throws as read_session, and io.
  explicit SessionStore(const std::filesystem::path& dir);

  const std::filesystem::path& dir() const { return session_.dir; }
  // What the session holds now; a change through the store replaces it, so references into it
  // last until the next change.
  const Session& session() const { return session_; }

  // Starts attempt N+1 of `take` in an empty folder under .incoming/. Throws facecap::Error: usage
  // (a take outside the plan), inconsistent (the take keeps the plan's max_attempts already), io.
  PendingAttempt begin_attempt(const std::string& take);
  // Flushes, renames into place and journals the attempt with its files' sizes and SHA-256 and
  // the QA figures; returns its folder. Throws facecap::Error (io: a full disk leaves the session
  // as it was before the attempt).
  std::filesystem::path commit_attempt(const PendingAttempt& attempt, const std::map<std::string, double>& qa = {});
  // Journals the attempt as failed (`why`) and removes its files. Throws facecap::Error (io).
  void fail_attempt(const PendingAttempt& attempt, const std::string& why);

  // The operator's choice of the attempt that counts. Throws facecap::Error: usage (unknown take),
  // inconsistent (that attempt is not committed), io.
  void mark_counted(const std::string& take, int attempt);
  // The operator's rejection of an attempt (a take skipped after it was recorded): it is kept but
  // never counts, so a resumed session asks for the take again. Throws as mark_counted.
  void reject_attempt(const std::string& take, int attempt);
  // An operator's correction of a take (its landmarks, say): `bytes` become
  // edits/TAKE/edit-N/FILE, journalled with `source`. Throws facecap::Error: usage (unknown take, a
  // file name that is not path-safe), io.
  std::filesystem::path add_edit(const std::string& take, const std::string& file, const std::string& bytes,
                                 const std::string& source);

  // SESSION/NAME for board captures ("calibration", "calibration_end"), written by a
  // CalibrationCapturesWriter (calibration_captures.h), which resumes on its own.
  std::filesystem::path calibration_dir(const std::string& name) const;
  // Journals the board captures under calibration_dir(name) with their checksums. Throws
  // facecap::Error: usage (another name), file_not_found, io.
  void commit_calibration(const std::string& name);
  // Journals the devices and their settings (a free-form map by device) when they differ from the
  // ones last journalled. Throws facecap::Error (io).
  void record_devices(const nlohmann::json& devices);

 private:
  void open_journal();
  void append(const nlohmann::json& entry);
  void require_committed(const std::string& take, int attempt) const;
  std::filesystem::path commit_folder(const std::filesystem::path& from, const std::string& to);

  Session session_;
  std::unique_ptr<SessionJournal> journal_;
};

}  // namespace facecap::session
