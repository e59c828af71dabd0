// The session store (session_store.h) and reader (session.h): attempts round trip with their
// checksums, retakes keep earlier attempts, the operator marks the one that counts, edits are
// journalled outside the attempts; damage is reported, leftovers of an interrupted attempt are
// removed on opening, and names that would reach paths are refused.
#include <gtest/gtest.h>

#include "facecap/session/session.h"
#include "facecap/session/session_layout.h"
#include "facecap/session/session_store.h"
#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "session_fixtures.h"
#include "test_support.h"

namespace facecap::session {
namespace {
namespace fs = std::filesystem;
using test::thrown_kind;

// An attempt with a photo and a one-frame scan whose bytes are `photo`.
fs::path commit(SessionStore& store, const std::string& take, const std::string& photo = "photo bytes",
                const std::map<std::string, double>& qa = {}) {
  const PendingAttempt a = store.begin_attempt(take);
  write_file_atomic(a.dir / "photo.png", photo);
  write_file_atomic(a.dir / "scan" / "frames" / "000.png", "frame bytes");
  return store.commit_attempt(a, qa);
}

TEST(SessionStore, AttemptsReadBackWithChecksumsAndResume) {
  test::ScratchDir dir("session_roundtrip"), rig("session_roundtrip_rig");
  test::write_text(rig / "rig.yaml", "format: facecap-rig\n");  // hashed, not parsed
  {
    SessionStart start = fixtures::start_of({"neutral", "brow_raise"}, "subject-1");
    start.rig_file = rig / "rig.yaml";
    SessionStore store(dir.path(), start);
    EXPECT_EQ(commit(store, "neutral", "photo bytes", {{"face_sharpness", 31.5}}), dir / "takes/neutral/attempt-1");
  }
  const Session s = read_session(dir.path());
  EXPECT_EQ(s.manifest.subject, "subject-1");
  EXPECT_EQ(s.manifest.operator_name, "tester");
  EXPECT_EQ(s.manifest.rig_file, (rig / "rig.yaml").string());
  EXPECT_EQ(s.manifest.rig_sha256, sha256_hex("format: facecap-rig\n"));
  EXPECT_EQ(s.remaining(), std::vector<std::string>{"brow_raise"});
  const AttemptRecord* a = s.counted("neutral");
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(s.photo_path("neutral"), dir / "takes/neutral/attempt-1/photo.png");
  EXPECT_EQ(s.scan_path("neutral"), dir / "takes/neutral/attempt-1/scan");
  ASSERT_EQ(a->files.size(), 2u);
  EXPECT_EQ(a->files[0].path, "takes/neutral/attempt-1/photo.png");
  // SHA-256 of "photo bytes" (sha256sum).
  EXPECT_EQ(a->files[0].sha256, "2a6927613ddc903379f3e02145f22074ccf048c7753cfa1ed8ee26c746682997");
  EXPECT_DOUBLE_EQ(a->qa.at("face_sharpness"), 31.5);
  EXPECT_EQ(thrown_kind([&] { s.photo_path("brow_raise"); }), ErrorKind::file_not_found);
  EXPECT_TRUE(verify_session(dir.path()).empty());
  // Resuming with the same subject and plan keeps the attempt; another plan or subject is refused.
  SessionStore again(dir.path(), fixtures::start_of({"neutral", "brow_raise"}, "subject-1"));
  EXPECT_NE(again.session().counted("neutral"), nullptr);
  EXPECT_EQ(thrown_kind([&] { SessionStore(dir.path(), fixtures::start_of({"neutral"}, "subject-1")); }),
            ErrorKind::inconsistent);
  EXPECT_EQ(thrown_kind([&] { SessionStore(dir.path(), fixtures::start_of({"neutral", "brow_raise"}, "subject-2")); }),
            ErrorKind::inconsistent);
}

TEST(SessionStore, RetakesKeepEarlierAttemptsAndTheOperatorMarksTheOneThatCounts) {
  test::ScratchDir dir("session_retake");
  {
    SessionStore store(dir.path(), fixtures::start_of({"neutral", "brow_raise"}, "s", 2));
    commit(store, "neutral", "first");
    commit(store, "neutral", "second");
    EXPECT_EQ(store.session().counted("neutral")->number, 2);  // the latest, until marked
    EXPECT_EQ(thrown_kind([&] { store.begin_attempt("neutral"); }), ErrorKind::inconsistent);  // max_attempts 2
    store.mark_counted("neutral", 1);
    EXPECT_EQ(thrown_kind([&] { store.mark_counted("neutral", 3); }), ErrorKind::inconsistent);
    EXPECT_EQ(thrown_kind([&] { store.mark_counted("eyes_wide", 1); }), ErrorKind::usage);
    const PendingAttempt failed = store.begin_attempt("brow_raise");
    store.fail_attempt(failed, "the subject blinked");
    EXPECT_EQ(thrown_kind([&] { store.mark_counted("brow_raise", 1); }), ErrorKind::inconsistent);  // not committed
  }
  const Session s = read_session(dir.path());
  EXPECT_EQ(s.counted("neutral")->number, 1);
  EXPECT_EQ(read_file(s.photo_path("neutral")), "first");
  EXPECT_EQ(read_file(dir / "takes/neutral/attempt-2/photo.png"), "second");  // kept
  ASSERT_EQ(s.take("brow_raise")->attempts.size(), 1u);
  EXPECT_EQ(s.take("brow_raise")->attempts[0].failure, "the subject blinked");
  EXPECT_EQ(s.counted("brow_raise"), nullptr);
  EXPECT_TRUE(verify_session(dir.path()).empty());
}

// A skipped take's attempt is kept but does not count, so a resumed session asks for the take
// again; marking it later makes it count after all, and rejecting a marked attempt drops the mark.
TEST(SessionStore, ARejectedAttemptIsKeptButDoesNotCount) {
  test::ScratchDir dir("session_reject");
  {
    SessionStore store(dir.path(), fixtures::start_of({"neutral", "brow_raise"}, "s", 3));
    commit(store, "neutral", "first");
    store.reject_attempt("neutral", 1);
    EXPECT_EQ(store.session().counted("neutral"), nullptr);
    EXPECT_EQ(store.session().remaining(), (std::vector<std::string>{"neutral", "brow_raise"}));
    EXPECT_EQ(thrown_kind([&] { store.reject_attempt("neutral", 2); }), ErrorKind::inconsistent);
    commit(store, "neutral", "second");
    EXPECT_EQ(store.session().counted("neutral")->number, 2);
    store.mark_counted("neutral", 1);  // the operator changes their mind: the rejected one counts
    EXPECT_EQ(store.session().counted("neutral")->number, 1);
    store.reject_attempt("neutral", 1);  // and back: the mark goes, the latest not rejected counts
  }
  const Session s = read_session(dir.path());
  EXPECT_EQ(s.counted("neutral")->number, 2);
  EXPECT_EQ(read_file(dir / "takes/neutral/attempt-1/photo.png"), "first");  // kept
  EXPECT_TRUE(verify_session(dir.path()).empty());
}

TEST(SessionStore, EditsLiveOutsideTheAttemptsAndTheLatestOneCounts) {
  test::ScratchDir dir("session_edits");
  SessionStore store(dir.path(), fixtures::start_of({"neutral"}));
  commit(store, "neutral");
  store.add_edit("neutral", "landmarks.json", "{\"v\": 1}", "console");
  const fs::path latest = store.add_edit("neutral", "landmarks.json", "{\"v\": 2}", "file:/tmp/l.json");
  EXPECT_EQ(latest, dir / "edits/neutral/edit-2/landmarks.json");
  const Session s = read_session(dir.path());
  ASSERT_EQ(s.edits.size(), 2u);
  EXPECT_EQ(s.edits[1].source, "file:/tmp/l.json");
  EXPECT_EQ(s.edits_for("neutral").at("landmarks.json"), latest);
  EXPECT_EQ(read_file(latest), "{\"v\": 2}");
  EXPECT_TRUE(verify_session(dir.path()).empty());
  EXPECT_EQ(thrown_kind([&] { store.add_edit("neutral", "../landmarks.json", "x", "console"); }), ErrorKind::usage);
  EXPECT_EQ(thrown_kind([&] { store.add_edit("brow_raise", "l.json", "x", "console"); }), ErrorKind::usage);
  write_file_atomic(latest, "{\"v\": 3}");  // changed behind the journal's back
  const auto problems = verify_session(dir.path());
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("edits/neutral/edit-2/landmarks.json"), std::string::npos) << problems[0];
}

TEST(SessionStore, DamageIsReported) {
  test::ScratchDir dir("session_damage");
  {
    SessionStore store(dir.path(), fixtures::start_of({"neutral", "brow_raise"}));
    commit(store, "neutral");
    commit(store, "brow_raise");
  }
  write_file_atomic(dir / "takes/neutral/attempt-1/photo.png", "photo bytez");
  fs::remove(dir / "takes/neutral/attempt-1/scan/frames/000.png");
  write_file_atomic(dir / "takes/brow_raise/attempt-1/extra.txt", "not the recorder's");
  auto problems = verify_session(dir.path());
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_NE(problems[0].find("photo.png: size or SHA-256 differs"), std::string::npos) << problems[0];
  EXPECT_NE(problems[1].find("000.png"), std::string::npos) << problems[1];
  EXPECT_NE(problems[2].find("extra.txt: not listed"), std::string::npos) << problems[2];

  // A line changed in the middle of the journal fails its checksum; the store will not add to it.
  std::string journal = read_file(dir / kJournalFile);
  journal.replace(journal.find("\"attempt\":1"), 11, "\"attempt\":7");
  write_file_atomic(dir / kJournalFile, journal);
  problems = verify_session(dir.path());
  EXPECT_NE(problems.front().find("journal.jsonl:1: damaged line"), std::string::npos) << problems.front();
  EXPECT_EQ(thrown_kind([&] { SessionStore{dir.path()}; }), ErrorKind::inconsistent);
  EXPECT_EQ(thrown_kind([&] { read_session(dir.path()); }), ErrorKind::inconsistent);  // readers do not guess past it
}

TEST(SessionStore, LeftoversOfAnInterruptedAttemptAreRemovedAndATornLineIsCutAway) {
  test::ScratchDir dir("session_leftovers");
  {
    SessionStore store(dir.path(), fixtures::start_of({"neutral", "brow_raise"}));
    commit(store, "neutral");
    const PendingAttempt a = store.begin_attempt("brow_raise");  // a crash while writing it
    write_file_atomic(a.dir / "photo.png", "half");
  }
  write_file_atomic(dir / "takes/brow_raise/attempt-1/photo.png", "renamed, never journalled");
  std::string journal = read_file(dir / kJournalFile);
  write_file_atomic(dir / kJournalFile, journal + "{\"event\":\"attempt\",\"take\":\"brow_r");  // a torn append
  SessionCheck check = check_session(dir.path());
  EXPECT_TRUE(check.problems.empty()) << check.problems.front();  // nothing committed is damaged
  EXPECT_EQ(check.leftovers, 2);
  EXPECT_TRUE(check.torn_tail);

  SessionStore store(dir.path());
  check = check_session(dir.path());
  EXPECT_EQ(check.leftovers, 0);
  EXPECT_FALSE(check.torn_tail);
  EXPECT_EQ(read_file(dir / kJournalFile), journal);
  commit(store, "brow_raise");  // appends after the last good line
  EXPECT_TRUE(verify_session(dir.path()).empty());
  EXPECT_EQ(read_session(dir.path()).counted("brow_raise")->number, 1);
}

TEST(SessionStore, NamesThatReachPathsAndAMissingConsentAreUsageErrors) {
  test::ScratchDir dir("session_names");
  for (const std::string subject : {"../../etc", "a\nb", "a/b", ".hidden", ""})
    EXPECT_EQ(thrown_kind([&] { SessionStore(dir / "s", fixtures::start_of({"neutral"}, subject)); }), ErrorKind::usage)
        << subject;
  SessionStart start = fixtures::start_of({"neutral"});
  start.operator_name = "op\terator";
  EXPECT_EQ(thrown_kind([&] { SessionStore(dir / "s", start); }), ErrorKind::usage);
  start = fixtures::start_of({"neutral"});
  start.plan_text = builtin_plan_text("default");  // requires a consent reference
  EXPECT_EQ(thrown_kind([&] { SessionStore(dir / "s", start); }), ErrorKind::usage);
  start.consent = "IRB-2026-17/subject-4";
  SessionStore store(dir / "s", start);
  EXPECT_EQ(read_session(dir / "s").manifest.consent, "IRB-2026-17/subject-4");
  EXPECT_EQ(thrown_kind([&] { store.begin_attempt("../neutral"); }), ErrorKind::usage);
  EXPECT_FALSE(fs::exists(dir / "s" / "takes"));
}

TEST(SessionStore, OtherVersionsAndDamagedManifestsAreRefused) {
  test::ScratchDir dir("session_bad");
  EXPECT_EQ(thrown_kind([&] { read_session(dir.path()); }), ErrorKind::file_not_found);
  test::write_text(dir / "session.json", R"({"format": "facecap-session", "version": 1, "subject": "s", "plan": [], "takes": []})");
  try {
    read_session(dir.path());
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::unsupported_version);
    EXPECT_NE(std::string(e.what()).find("version 1 session"), std::string::npos) << e.what();
  }
  test::write_text(dir / "session.json", "not json");
  EXPECT_EQ(thrown_kind([&] { read_session(dir.path()); }), ErrorKind::malformed);
  // A journal line whose file path leaves the session folder.
  test::ScratchDir ok("session_escape");
  { SessionStore store(ok.path(), fixtures::start_of({"neutral"})); }
  SessionJournal journal(ok / kJournalFile);
  journal.append({{"event", "attempt"}, {"take", "neutral"}, {"attempt", 1}, {"status", "committed"},
                  {"folder", "takes/neutral/attempt-1"},
                  {"files", {{{"path", "../../etc/passwd"}, {"bytes", 1}, {"sha256", "0"}}}}});
  EXPECT_EQ(thrown_kind([&] { read_session(ok.path()); }), ErrorKind::malformed);
  const auto problems = verify_session(ok.path());
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("leaves the session folder"), std::string::npos) << problems[0];
}

}  // namespace
}  // namespace facecap::session
