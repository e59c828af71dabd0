// replay://SESSION (capture/session_replay.h) end to end: a session captured unattended from the
// virtual rig at 320x256 (the quick plan), captured again from its replay into a new session,
// gives every take file byte for byte; and a range camera that goes away in the middle of a take
// (sim://rig's disconnect_after) leaves that attempt journalled as failed, exits 4 with one line,
// keeps the session sound and resumable, and its replay reproduces the failure attempt by attempt.
#include <gtest/gtest.h>

#include "capture_support.h"
#include "facecap/capture/session_replay.h"
#include "facecap/core/error.h"
#include "facecap/session/session.h"
#include "test_support.h"

namespace facecap {
namespace {
namespace fs = std::filesystem;
using test::run_facecap;

const char* const kSimUri = "sim://rig?size=320x256";

std::string replay_uri(const fs::path& session) { return "replay://" + session.string(); }

// The unattended capture of the quick plan from the virtual rig at 320x256, into `session`.
std::vector<std::string> unattended(const fs::path& rig, const std::string& uri, const fs::path& session) {
  std::vector<std::string> args = test::quick_capture_args(rig, uri, session);
  args.push_back("--yes");
  return args;
}

// A plan whose first take (cheek_raise) the quick plan's sessions lack.
fs::path plan_with_another_take(const fs::path& dir) {
  std::string text = read_file(test::fixtures() / "plans" / "quick.yaml");
  const std::string entries = "entries:\n";
  text.insert(text.find(entries) + entries.size(),
              "  - take: cheek_raise\n    prompt:\n      en: \"smile\"\n      ja: \"笑ってください\"\n"
              "    facs: [AU6, AU12]\n    captures: both\n    max_attempts: 1\n");
  test::write_text(dir / "more.yaml", text);
  return dir / "more.yaml";
}

// One recorded session for every check of it (CTest runs each TEST in a process of its own, and
// rendering the session is the cost).
TEST(SessionReplay, CapturingAgainFromTheReplayWritesEveryTakeFileByteForByte) {
  test::ScratchDir dir("session_replay");
  const fs::path rig = test::sim_rig_file(dir.path(), 320, 256), recorded = dir / "recorded", again = dir / "again";
  ASSERT_EQ(run_facecap(unattended(rig, kSimUri, recorded), 600).exit_code, 0);
  const auto r = run_facecap(unattended(rig, replay_uri(recorded), again), 600);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(run_facecap({"session", "check", recorded.string()}).exit_code, 0);
  EXPECT_EQ(run_facecap({"session", "check", again.string()}).exit_code, 0);
  test::expect_same_take_files(recorded, again);
  const session::Session s = session::read_session(again);
  EXPECT_TRUE(s.remaining().empty());
  // The replayed devices are journalled as what they are, not as the virtual rig.
  EXPECT_EQ(s.devices.at("photo").at("uri").get<std::string>(), replay_uri(recorded));

  // A take the recording lacks, an attempt it never made, a board capture it never had.
  capture::SessionReplay replay(replay_uri(recorded));
  capture::CaptureHooks& hooks = replay.take_hooks();
  EXPECT_EQ(test::thrown_kind([&] { hooks.before_attempt("cheek_raise", 0, 1); }), ErrorKind::device_not_found);
  EXPECT_EQ(test::thrown_kind([&] { hooks.before_attempt("neutral", 0, 2); }), ErrorKind::device_not_found);
  EXPECT_EQ(test::thrown_kind([&] { hooks.before_attempt("neutral", 0, 1); }), std::nullopt);
  EXPECT_EQ(test::thrown_kind([&] { replay.board_hooks("calibration").before_attempt("000", 0, 1); }),
            ErrorKind::device_not_found);
  // Through the command: the plan's first take is not in the recording, so it stops there (exit 4).
  std::vector<std::string> args = unattended(rig, replay_uri(recorded), dir / "more");
  args[2] = plan_with_another_take(dir.path()).string();
  const auto more = run_facecap(args, 120);
  EXPECT_EQ(more.exit_code, 4) << more.err;
  ASSERT_EQ(test::error_lines(more).size(), 1u) << more.err;
  EXPECT_NE(test::error_lines(more)[0].find("no take 'cheek_raise'"), std::string::npos) << more.err;
}

// The flags are checked before any device is opened, so a folder holding only a manifest will do.
TEST(SessionReplay, TheReplayIsOneUriForBothDevicesAndNeverTheSessionBeingWritten) {
  test::ScratchDir dir("session_replay_flags");
  const fs::path rig = test::sim_rig_file(dir.path(), 320, 256), recorded = dir / "recorded";
  fs::create_directories(recorded);
  test::write_text(recorded / "session.json", "{}");
  std::vector<std::string> mixed = test::quick_capture_args(rig, replay_uri(recorded), dir / "mixed");
  mixed[8] = kSimUri;  // the range finder
  EXPECT_EQ(run_facecap(mixed).exit_code, 2);
  const auto onto_itself = run_facecap(test::quick_capture_args(rig, replay_uri(recorded), recorded));
  EXPECT_EQ(onto_itself.exit_code, 2) << onto_itself.err;
  EXPECT_EQ(test::error_lines(onto_itself).size(), 1u) << onto_itself.err;
  EXPECT_EQ(read_file(recorded / "session.json"), "{}");  // untouched
  EXPECT_FALSE(fs::exists(dir / "mixed"));
}

// The range camera goes away after 5 frames: the photo and 5 of the scan's frames of the first
// take are captured, then the camera is gone.
TEST(SessionReplay, ACameraThatDisconnectsMidTakeFailsTheAttemptAndTheSessionResumes) {
  test::ScratchDir dir("session_replay_disconnect");
  const fs::path rig = test::sim_rig_file(dir.path(), 320, 256), session = dir / "disconnected";
  const auto r = run_facecap(unattended(rig, std::string(kSimUri) + "&disconnect_after=5", session), 300);
  EXPECT_EQ(r.exit_code, 4) << r.err;
  ASSERT_EQ(test::error_lines(r).size(), 1u) << r.err;
  EXPECT_NE(test::error_lines(r)[0].find("went away"), std::string::npos) << r.err;
  EXPECT_EQ(run_facecap({"session", "check", session.string()}).exit_code, 0);
  {
    const session::Session recorded = session::read_session(session);
    const session::TakeState& neutral = *recorded.take("neutral");
    ASSERT_EQ(neutral.attempts.size(), 1u);
    EXPECT_EQ(neutral.attempts[0].status, session::AttemptStatus::failed);
    EXPECT_NE(neutral.attempts[0].failure.find("went away"), std::string::npos) << neutral.attempts[0].failure;
  }

  // Resumed with the camera back: every take is counted, the neutral at its second attempt.
  const auto resumed = run_facecap(unattended(rig, kSimUri, session), 600);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(run_facecap({"session", "check", session.string()}).exit_code, 0);
  const session::Session s = session::read_session(session);
  EXPECT_TRUE(s.remaining().empty());
  ASSERT_NE(s.counted("neutral"), nullptr);
  EXPECT_EQ(s.counted("neutral")->number, 2);

  // Its replay fails where the recording failed (exit 4), then, resumed, serves attempt 2.
  const fs::path again = dir / "disconnected_again";
  const std::vector<std::string> replayed = unattended(rig, replay_uri(session), again);
  EXPECT_EQ(run_facecap(replayed, 300).exit_code, 4);
  const auto replay_resumed = run_facecap(replayed, 600);
  ASSERT_EQ(replay_resumed.exit_code, 0) << replay_resumed.err;
  EXPECT_EQ(run_facecap({"session", "check", again.string()}).exit_code, 0);
  test::expect_same_take_files(session, again);
}

}  // namespace
}  // namespace facecap
