// Crash safety of the session store (session_store.h): the crash driver (session_crash_driver.cpp)
// records a session through the store and is killed with SIGKILL at 50 seeded random instants,
// mid-write included, then resumed; every time `check_session` finds the session sound and nothing
// committed is lost; at the end every take is there exactly once as the counted attempt. And a
// full disk (a file-size limit: RLIMIT_FSIZE with SIGXFSZ ignored, which works for root and
// non-root alike and needs no mount) gives exit 3 with one clear line, keeps every earlier
// attempt, and the session resumes once there is room.
#include <gtest/gtest.h>

#include <chrono>
#include <random>

#include "facecap/session/session.h"
#include "session_fixtures.h"
#include "test_support.h"

namespace facecap::session {
namespace {
namespace fs = std::filesystem;

const fs::path kDriver = FACECAP_CRASH_DRIVER;

int committed_attempts(const fs::path& dir) {
  if (!fs::exists(dir / "session.json")) return 0;
  int n = 0;
  for (const auto& t : read_session(dir).takes) n += t.committed_count();
  return n;
}

// What a finished run of the driver leaves: each take's wanted attempts, the first marked at
// even places (fixtures::crash_attempts_wanted), so each take counts exactly one attempt.
void expect_finished(const fs::path& dir, std::size_t take_count = 0) {
  const Session s = read_session(dir);
  const auto takes = fixtures::crash_takes(take_count);
  ASSERT_EQ(s.takes.size(), takes.size());
  for (std::size_t i = 0; i < takes.size(); ++i) {
    const TakeState& t = s.takes[i];
    EXPECT_EQ(t.committed_count(), fixtures::crash_attempts_wanted(i)) << t.name;
    ASSERT_NE(t.counted(), nullptr) << t.name;
    if (fixtures::crash_attempts_wanted(i) > 1) {
      EXPECT_EQ(t.marked, t.counted()->number) << t.name;
    }
    EXPECT_TRUE(fs::exists(s.photo_path(t.name))) << t.name;
  }
  EXPECT_TRUE(s.remaining().empty());
}

// The instants are seeded draws, scaled by how long an attempt takes on this machine (the mean of
// a run's first six): a run is killed within its first two and a half attempts' time, so most runs
// die in the middle of an attempt's files or its commit while others get attempts committed. The
// machine is shared, so the scale follows what happens: doubled after five kills in a row that
// committed nothing (before the manifest was written, too), halved when a run finishes its session unkilled (the next run then starts a
// new session). The test ends after the 50th kill, and finishes the session it was in.
TEST(SessionCrash, KilledAtFiftyRandomInstantsAndResumedEveryTakeCountsOnce) {
  test::ScratchDir first("session_crash_six"), dir("session_crash");
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(test::run_process(kDriver, {first.path().string(), "--stop-after", "6"}).exit_code, 0);
  double scale = 2.5 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / 6;

  std::mt19937 rng(20261222);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int sessions = 1, killed = 0, interrupted_mid_attempt = 0, mid_frames = 0, committed = 0;
  int before = 0, stalled = 0;
  fs::path session = dir / "1";
  for (int run = 0; killed < 50 && run < 300; ++run) {
    const auto r = test::run_process(kDriver, {session.string()}, unit(rng) * scale);
    if (r.exit_code != 128 + SIGKILL) {
      ASSERT_EQ(r.exit_code, 0) << "run " << run << ": " << r.err;
      expect_finished(session);
      session = dir / std::to_string(++sessions);
      before = 0;
      scale /= 2;
      continue;
    }
    ++killed;
    if (!fs::exists(session / "session.json")) {  // killed before the manifest was in place
      // A start slower than the scale allows (a sanitizer's start-up): the scale grows as for a
      // stall, or no run would ever reach an attempt.
      if (++stalled == 5) scale *= 2, stalled = 0;
      continue;
    }
    if (test::killed_while_writing_frames(session, fixtures::kCrashScanFrames)) ++mid_frames;
    const SessionCheck check = check_session(session);
    EXPECT_TRUE(check.problems.empty()) << "after run " << run << ": " << check.problems.front();
    if (check.leftovers > 0 || check.torn_tail) ++interrupted_mid_attempt;
    const int now = committed_attempts(session);
    EXPECT_GE(now, before) << "run " << run << " lost a committed attempt";
    committed += now - before;
    stalled = now > before ? 0 : stalled + 1;
    if (stalled == 5) {
      scale *= 2;
      stalled = 0;
    }
    before = now;
  }
  std::printf("%d kills, %d in the middle of an attempt (%d while writing its frames); %d attempts committed "
              "between kills in %d session(s)\n", killed, interrupted_mid_attempt, mid_frames, committed, sessions);
  EXPECT_EQ(killed, 50);
  EXPECT_GE(interrupted_mid_attempt, 10);  // often inside an attempt
  EXPECT_GE(mid_frames, 3);                // some of them while its scan frames were being written
  EXPECT_GE(committed, 3);                 // runs that resume get attempts committed
  ASSERT_EQ(test::run_process(kDriver, {session.string()}).exit_code, 0);
  EXPECT_TRUE(verify_session(session).empty());
  expect_finished(session);
}

TEST(SessionCrash, AFullDiskIsExitThreeKeepsEarlierAttemptsAndResumesLater) {
  test::ScratchDir dir("session_disk_full");
  const std::vector<std::string> four{"--takes", "4"};
  auto driver = [&](std::vector<std::string> args) {
    args.insert(args.begin(), dir.path().string());
    args.insert(args.end(), four.begin(), four.end());
    return test::run_process(kDriver, args);
  };
  ASSERT_EQ(driver({"--stop-after", "2"}).exit_code, 0);
  ASSERT_EQ(committed_attempts(dir.path()), 2);
  const Session before = read_session(dir.path());

  // 256 KiB per file: the journal fits, a 1 MiB photo does not.
  const auto full = driver({"--fsize-limit", "262144"});
  EXPECT_EQ(full.exit_code, 3) << full.err;
  ASSERT_EQ(full.err_lines().size(), 1u) << full.err;
  EXPECT_NE(full.err.find("photo.png"), std::string::npos) << full.err;
  EXPECT_NE(full.err.find("File too large"), std::string::npos) << full.err;

  EXPECT_TRUE(verify_session(dir.path()).empty());
  EXPECT_EQ(committed_attempts(dir.path()), 2);
  const Session after = read_session(dir.path());
  for (const auto& t : before.takes)
    if (t.counted()) {
      ASSERT_NE(after.counted(t.name), nullptr) << t.name;
      EXPECT_EQ(after.counted(t.name)->files.size(), t.counted()->files.size()) << t.name;
    }

  ASSERT_EQ(driver({}).exit_code, 0);
  EXPECT_TRUE(verify_session(dir.path()).empty());
  expect_finished(dir.path(), 4);
}

}  // namespace
}  // namespace facecap::session
