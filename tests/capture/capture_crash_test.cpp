// Crash safety of `facecap capture` itself: the unattended capture of the quick plan on the
// virtual rig at 160x128 is killed with SIGKILL at seeded random instants (FACECAP_CAPTURE_KILLS of
// them: 6 in the slow test, 50 in the sweep), every other one after a seeded number of an
// attempt's scan frames are on disk (so while frames are being written), and resumed each time. After every kill the session checks sound (session.h's check_session, what `facecap
// session check` runs); the finished session holds every take exactly once, as its counted
// attempt, with the files an unkilled capture writes (sim://rig seeds each attempt by take and
// attempt, so a resumed attempt draws what the killed one would have).
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <iostream>
#include <random>
#include <thread>

#include "capture_support.h"
#include "facecap/session/session.h"
#include "test_support.h"

// The sweep's build sets both, so that its test has a name of its own.
#ifndef FACECAP_CAPTURE_KILLS
#define FACECAP_CAPTURE_KILLS 6
#define FACECAP_CAPTURE_CRASH_SUITE CaptureCrash
#endif

namespace facecap {
namespace {
namespace fs = std::filesystem;

const char* const kUri = "sim://rig?size=160x128";
constexpr int kScanFrames = 58;  // the virtual rig's sequence at 160x128

std::vector<std::string> unattended(const fs::path& rig, const fs::path& session) {
  std::vector<std::string> args = test::quick_capture_args(rig, kUri, session);
  args.push_back("--yes");
  return args;
}

// The scan frames of the attempts not yet committed (SESSION/.incoming/*/scan/frames/) written
// since `since`: a killed run's leftovers stay there until the next run's writer clears them.
int incoming_frames(const fs::path& session, fs::file_time_type since) {
  std::error_code ec;
  int n = 0;
  for (fs::directory_iterator attempt(session / ".incoming", ec), end; !ec && attempt != end; attempt.increment(ec))
    for (fs::directory_iterator f(attempt->path() / "scan" / "frames", ec), fend; !ec && f != fend; f.increment(ec))
      if (f->last_write_time(ec) >= since && !ec) ++n;
  return n;
}

// Runs the capture and kills it with SIGKILL once `frames` scan frames of an uncommitted attempt
// are on disk, so that it dies while frames are being written; the exit code as run_process
// gives it (128 + the signal when killed).
int run_killed_at_frame(const std::vector<std::string>& args, const fs::path& session, int frames) {
  std::vector<std::string> storage{test::facecap_executable().string()};
  storage.insert(storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : storage) argv.push_back(a.data());
  argv.push_back(nullptr);
  const fs::file_time_type started = fs::file_time_type::clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    const int null = open("/dev/null", O_RDWR);
    dup2(null, STDIN_FILENO);
    dup2(null, STDOUT_FILENO);
    dup2(null, STDERR_FILENO);
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  const auto until = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (incoming_frames(session, started) >= frames || std::chrono::steady_clock::now() > until) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : WEXITSTATUS(status);
}

// A finished session: every take once, attempt 1 counted, its files those of the unkilled run.
void expect_finished_like(const fs::path& session, const fs::path& reference) {
  const session::Session s = session::read_session(session);
  EXPECT_TRUE(s.remaining().empty());
  for (const session::TakeState& take : s.takes) {
    EXPECT_EQ(take.committed_count(), 1) << take.name;
    ASSERT_NE(take.counted(), nullptr) << take.name;
    EXPECT_EQ(take.counted()->number, 1) << take.name;
  }
  test::expect_same_take_files(reference, session);
}

TEST(FACECAP_CAPTURE_CRASH_SUITE, KilledAtRandomInstantsAndResumedEveryTakeCountsOnce) {
  test::ScratchDir dir("capture_crash");
  const fs::path rig = test::sim_rig_file(dir.path(), 160, 128), reference = dir / "reference";
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(test::run_facecap(unattended(rig, reference), 600).exit_code, 0);
  // The instants cover an unkilled run's whole time, start-up included.
  const double whole_run_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::mt19937 rng(20261222);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int sessions = 1, killed = 0, mid_frames = 0, finished_unkilled = 0;
  fs::path session = dir / "1";
  std::string instants;
  std::uniform_int_distribution<int> frame(1, kScanFrames - 1);
  for (int run = 0; killed < FACECAP_CAPTURE_KILLS; ++run) {
    // Every other run dies while an attempt's scan frames are being written, after a seeded number
    // of them; the others at a seeded instant of the whole run.
    const bool at_frame = run % 2 == 1;
    const double instant = unit(rng) * whole_run_s;
    const int frames = frame(rng);
    const int exit_code = at_frame ? run_killed_at_frame(unattended(rig, session), session, frames)
                                   : test::run_process(test::facecap_executable(), unattended(rig, session), instant).exit_code;
    char line[64];
    if (at_frame) std::snprintf(line, sizeof line, " frame %d", frames);
    else std::snprintf(line, sizeof line, " %.2fs", instant);
    instants += line;
    if (exit_code != 128 + SIGKILL) {
      instants += "(done)";
      // The run beat its instant: it must have finished the session; the next starts a new one.
      ASSERT_EQ(exit_code, 0);
      expect_finished_like(session, reference);
      ++finished_unkilled;
      session = dir / std::to_string(++sessions);
      continue;
    }
    ++killed;
    if (test::killed_while_writing_frames(session, kScanFrames)) ++mid_frames;
    if (!fs::exists(session / "session.json")) continue;  // killed before the session was made
    const session::SessionCheck check = session::check_session(session);
    EXPECT_TRUE(check.problems.empty()) << "after kill " << killed << " at " << instant << " s: " << check.problems.front();
  }
  ASSERT_EQ(test::run_facecap(unattended(rig, session), 600).exit_code, 0);
  EXPECT_TRUE(session::check_session(session).problems.empty());
  expect_finished_like(session, reference);

  std::cout << "unkilled run " << whole_run_s << " s; " << killed << " kills at seeded instants:" << instants
            << "; " << mid_frames << " while scan frames were being written, " << finished_unkilled
            << " run(s) finished first, " << sessions << " session(s)\n";
  RecordProperty("kill_instants_s", instants);
  RecordProperty("killed_mid_frames", mid_frames);
}

}  // namespace
}  // namespace facecap
