#include "facecap/session/session_store.h"

#include <algorithm>

#include "facecap/session/durable_files.h"
#include "facecap/session/path_names.h"
#include "facecap/session/session_layout.h"
#include "facecap/core/error.h"
#include "facecap/core/file_io.h"

namespace facecap::session {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

void require_no_control_characters(const std::string& text, const std::string& what) {
  for (const char c : text)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) throw Error(ErrorKind::usage, what, "must not hold control characters");
}

SessionManifest manifest_for(const SessionStart& start, const Plan& plan) {
  require_path_safe_name(start.subject, "subject id");
  if (!start.operator_name.empty()) require_path_safe_name(start.operator_name, "operator name");
  require_no_control_characters(start.consent, "--consent");
  if (plan.requires_consent && start.consent.empty())
    throw Error(ErrorKind::usage, "--consent", "the plan '" + plan.name + "' requires the subject's consent reference");
  SessionManifest m;
  m.subject = start.subject;
  m.operator_name = start.operator_name;
  m.consent = start.consent;
  if (!start.rig_file.empty()) {
    m.rig_file = start.rig_file.string();
    m.rig_sha256 = sha256_hex(read_file(start.rig_file, 16u << 20));
  }
  m.plan_name = plan.name;
  m.plan_sha256 = sha256_hex(start.plan_text);
  return m;
}

}  // namespace

SessionStore::SessionStore(const fs::path& dir, const SessionStart& start) {
  const Plan plan = parse_plan(start.plan_text, start.plan_source);
  const SessionManifest wanted = manifest_for(start, plan);
  std::error_code ec;
  if (!fs::exists(dir / kManifestFile, ec)) {
    ensure_directory(dir);
    write_file_atomic(dir / kPlanFile, start.plan_text);
    write_file_atomic(dir / kManifestFile, format_session_manifest(wanted));
    sync_path(dir);
  }
  session_ = read_session(dir);
  const std::string manifest = (dir / kManifestFile).string();
  if (session_.manifest.subject != wanted.subject)
    throw Error(ErrorKind::inconsistent, manifest,
                "is a session of subject '" + session_.manifest.subject + "', not '" + wanted.subject + "'; cannot resume");
  if (session_.manifest.plan_sha256 != wanted.plan_sha256)
    throw Error(ErrorKind::inconsistent, manifest, "follows another plan ('" + session_.manifest.plan_name + "'); cannot resume");
  open_journal();
}

SessionStore::SessionStore(const fs::path& dir) {
  session_ = read_session(dir);
  open_journal();
}

void SessionStore::open_journal() {
  journal_ = std::make_unique<SessionJournal>(session_.dir / kJournalFile);
  for (const fs::path& leftover : uncommitted_leftovers(session_)) {
    std::error_code ec;
    fs::remove_all(leftover, ec);
    if (ec) throw Error(ErrorKind::io, leftover.string(), "cannot remove an interrupted attempt's leftovers: " + ec.message());
  }
}

void SessionStore::append(const json& entry) {
  // Applied to a copy first: a line the reader would refuse never reaches the journal.
  Session next = session_;
  apply_journal_entry(next, entry, kJournalFile);
  journal_->append(entry);
  session_ = std::move(next);
}

fs::path SessionStore::commit_folder(const fs::path& from, const std::string& to) {
  const fs::path target = session_.dir / to;
  sync_tree(from);
  ensure_directory(target.parent_path());
  // The take's (or edit's) folder and takes/ (edits/) may have been made just now: their names too
  // must be on disk before the attempt's.
  sync_path(target.parent_path().parent_path());
  sync_path(session_.dir);
  rename_durably(from, target);
  return target;
}

namespace {

const PlanTake& require_take(const Session& s, const std::string& take) {
  const PlanTake* t = s.plan.find(take);
  if (!t) throw Error(ErrorKind::usage, "take '" + take + "'", "is not a take of the session's plan ('" + s.plan.name + "')");
  return *t;
}

json files_json(const std::vector<FileDigest>& files) {
  json a = json::array();
  for (const auto& f : files) a.push_back({{"path", f.path}, {"bytes", f.bytes}, {"sha256", f.sha256}});
  return a;
}

}  // namespace

PendingAttempt SessionStore::begin_attempt(const std::string& take) {
  const PlanTake& planned = require_take(session_, take);
  const TakeState& state = *session_.take(take);
  if (state.committed_count() >= planned.max_attempts)
    throw Error(ErrorKind::inconsistent, "take '" + take + "'",
                "keeps " + std::to_string(planned.max_attempts) + " committed attempts already, the plan's max_attempts");
  PendingAttempt p{take, state.next_attempt_number(), {}};
  p.dir = session_.dir / kIncomingFolder / (take + "-attempt-" + std::to_string(p.number));
  std::error_code ec;
  fs::remove_all(p.dir, ec);
  if (ec) throw Error(ErrorKind::io, p.dir.string(), "cannot clear: " + ec.message());
  ensure_directory(p.dir);
  return p;
}

fs::path SessionStore::commit_attempt(const PendingAttempt& attempt, const std::map<std::string, double>& qa) {
  const std::string folder = attempt_folder(attempt.take, attempt.number);
  const fs::path target = commit_folder(attempt.dir, folder);
  const json entry = {{"event", "attempt"}, {"take", attempt.take},   {"attempt", attempt.number},
                      {"status", "committed"}, {"folder", folder},
                      {"files", files_json(digest_tree(session_.dir, folder))}, {"qa", qa}};
  try {
    append(entry);
  } catch (const Error&) {
    std::error_code ec;
    fs::remove_all(target, ec);  // never journalled, so never committed; opening again would remove it too
    throw;
  }
  return target;
}

void SessionStore::fail_attempt(const PendingAttempt& attempt, const std::string& why) {
  std::error_code ec;
  fs::remove_all(attempt.dir, ec);
  append({{"event", "attempt"}, {"take", attempt.take}, {"attempt", attempt.number}, {"status", "failed"}, {"failure", why}});
}

void SessionStore::mark_counted(const std::string& take, int attempt) {
  require_committed(take, attempt);
  append({{"event", "count"}, {"take", take}, {"attempt", attempt}});
}

void SessionStore::reject_attempt(const std::string& take, int attempt) {
  require_committed(take, attempt);
  append({{"event", "reject"}, {"take", take}, {"attempt", attempt}});
}

void SessionStore::require_committed(const std::string& take, int attempt) const {
  require_take(session_, take);
  const auto& attempts = session_.take(take)->attempts;
  const bool committed = std::any_of(attempts.begin(), attempts.end(), [&](const AttemptRecord& a) {
    return a.number == attempt && a.status == AttemptStatus::committed;
  });
  if (!committed)
    throw Error(ErrorKind::inconsistent, "take '" + take + "'", "has no committed attempt " + std::to_string(attempt));
}

fs::path SessionStore::add_edit(const std::string& take, const std::string& file, const std::string& bytes,
                                const std::string& source) {
  require_take(session_, take);
  require_path_safe_name(file, "edit file name");
  require_no_control_characters(source, "edit source");
  const int number = 1 + static_cast<int>(std::count_if(session_.edits.begin(), session_.edits.end(),
                                                         [&](const EditRecord& e) { return e.take == take; }));
  const fs::path incoming = session_.dir / kIncomingFolder / (take + "-edit-" + std::to_string(number));
  const std::string folder = edit_folder(take, number);
  const fs::path target = session_.dir / folder;
  std::error_code ec;
  fs::remove_all(incoming, ec);
  try {
    write_file_atomic(incoming / file, bytes);
    commit_folder(incoming, folder);
    append({{"event", "edit"}, {"take", take}, {"file", file}, {"source", source},
            {"files", files_json({digest_file(session_.dir, folder + "/" + file)})}});
  } catch (const Error&) {
    fs::remove_all(incoming, ec);  // never journalled: not an edit; opening again would remove these too
    fs::remove_all(target, ec);
    throw;
  }
  return target / file;
}

fs::path SessionStore::calibration_dir(const std::string& name) const {
  if (!is_calibration_name(name))
    throw Error(ErrorKind::usage, "calibration '" + name + "'", "board captures are 'calibration' or 'calibration_end'");
  return session_.dir / name;
}

void SessionStore::commit_calibration(const std::string& name) {
  const fs::path dir = calibration_dir(name);
  sync_tree(dir);
  append({{"event", "calibration"}, {"name", name}, {"files", files_json(digest_tree(session_.dir, name))}});
}

void SessionStore::record_devices(const json& devices) {
  if (session_.devices == devices) return;
  append({{"event", "devices"}, {"devices", devices}});
}

}  // namespace facecap::session
