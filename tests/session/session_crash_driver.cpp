// The crash-safety tests' capture: records a session's attempts through the session store in a
// loop, with files of a real take's sizes, resuming whatever the folder holds. The tests kill it
// at random instants (session_crash_test.cpp) or run it under a file-size limit.
//
//   session_crash_driver DIR [--fsize-limit BYTES] [--stop-after N] [--takes N]
//
// The plan is the default plan's takes (fixtures::crash_takes), or its first N with --takes.
// Takes at even places of the plan are taken twice and the operator then marks the first attempt
// as the one that counts; the others once. --stop-after ends the run after N commits.
// --fsize-limit sets RLIMIT_FSIZE with SIGXFSZ ignored, so a write past it fails as on a full disk.
// Errors print one line and exit with the project's exit code (docs/errors.md).
#include <sys/resource.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include "facecap/session/session_store.h"
#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "session_fixtures.h"

namespace {
using namespace facecap;
using namespace facecap::session;
namespace fs = std::filesystem;

// A 1280x1024 photo's PNG is about 1 MiB and a range camera frame's a few hundred KiB; a real
// scan has 58 frames, here 8 keep the test's time down while each attempt is still 2 MiB in 10 files.
constexpr int kScanFrames = fixtures::kCrashScanFrames;
constexpr std::size_t kPhotoBytes = 1u << 20;
constexpr std::size_t kFrameBytes = 128u << 10;

std::string noise(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::string out(n, '\0');
  for (std::size_t i = 0; i < n; i += 8) {
    const std::uint64_t v = rng();
    for (std::size_t k = 0; k < 8 && i + k < n; ++k) out[i + k] = static_cast<char>(v >> (8 * k));
  }
  return out;
}

// The files of an attempt, as the take recorder writes them: photo.png, then the scan folder.
void write_attempt_files(const PendingAttempt& a) {
  const std::uint64_t seed = std::hash<std::string>{}(a.take) * 131 + static_cast<std::uint64_t>(a.number);
  write_file_atomic(a.dir / "photo.png", noise(kPhotoBytes, seed));
  write_file_atomic(a.dir / "scan" / "sequence.json", "{\"frames\": " + std::to_string(kScanFrames) + "}\n");
  for (int f = 0; f < kScanFrames; ++f) {
    char name[16];
    std::snprintf(name, sizeof name, "%03d.png", f);
    write_file_atomic(a.dir / "scan" / "frames" / name, noise(kFrameBytes, seed * 977 + static_cast<std::uint64_t>(f)));
  }
}

void record_attempt(SessionStore& store, const std::string& take) {
  const PendingAttempt a = store.begin_attempt(take);
  try {
    write_attempt_files(a);
    store.commit_attempt(a, {{"face_sharpness", 42.0}});
  } catch (const Error& e) {
    try {
      store.fail_attempt(a, e.what());
    } catch (const Error&) {
      // The journal is out of room too; the first error is the one to report.
    }
    throw;
  }
}

int run(const fs::path& dir, int stop_after, std::size_t take_count) {
  SessionStore store(dir, fixtures::start_of(fixtures::crash_takes(take_count), "crash-subject"));
  int commits = 0;
  const std::vector<std::string> takes = store.session().plan.take_names();
  for (std::size_t i = 0; i < takes.size(); ++i) {
    const std::string& take = takes[i];
    while (store.session().take(take)->committed_count() < fixtures::crash_attempts_wanted(i)) {
      if (commits == stop_after) return 0;
      record_attempt(store, take);
      ++commits;
    }
    if (fixtures::crash_attempts_wanted(i) > 1 && store.session().take(take)->marked != 1) store.mark_counted(take, 1);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s DIR [--fsize-limit BYTES] [--stop-after N] [--takes N]\n", argv[0]);
    return 2;
  }
  int stop_after = -1;
  std::size_t take_count = 0;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    const long long value = std::atoll(argv[i + 1]);
    if (flag == "--stop-after") {
      stop_after = static_cast<int>(value);
    } else if (flag == "--takes") {
      take_count = static_cast<std::size_t>(value);
    } else if (flag == "--fsize-limit") {
      const rlimit limit{static_cast<rlim_t>(value), static_cast<rlim_t>(value)};
      std::signal(SIGXFSZ, SIG_IGN);  // a write past the limit then fails with EFBIG, as on a full disk
      if (setrlimit(RLIMIT_FSIZE, &limit) != 0) return 70;
    } else {
      std::fprintf(stderr, "%s: unknown flag %s\n", argv[0], flag.c_str());
      return 2;
    }
  }
  try {
    return run(argv[1], stop_after, take_count);
  } catch (const Error& e) {
    std::fprintf(stderr, "session_crash_driver: error: %s\n", e.what());
    return exit_code_for(e.kind());
  }
}
