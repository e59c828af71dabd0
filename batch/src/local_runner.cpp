#include "facecap/batch/local_runner.h"

#include <chrono>
#include <thread>

#include "facecap/batch/subprocess.h"
#include "facecap/core/error.h"
#include "facecap/core/file_io.h"

namespace facecap::batch {
namespace {

struct Pool {
  const std::vector<LocalJob>& jobs;
  std::vector<LocalState> state;
  std::vector<int> exit_codes;
  std::vector<pid_t> pids;
  std::size_t running = 0;

  explicit Pool(const std::vector<LocalJob>& j)
      : jobs(j), state(j.size(), LocalState::waiting), exit_codes(j.size(), -1), pids(j.size(), -1) {}

  // waiting jobs become blocked when a prerequisite failed; returns whether `i` may start.
  bool ready(std::size_t i) {
    for (std::size_t a : jobs[i].after) {
      if (state[a] == LocalState::failed || state[a] == LocalState::blocked) {
        state[i] = LocalState::blocked;
        return false;
      }
      if (state[a] != LocalState::done) return false;
    }
    return true;
  }

  void start(std::size_t i) {
    ensure_directory(jobs[i].log.parent_path());
    try {
      pids[i] = spawn_logged(jobs[i].argv, jobs[i].log);
    } catch (const Error&) {
      state[i] = LocalState::failed;  // a program that cannot start fails its job, not the batch
      exit_codes[i] = 127;            // what a shell reports for a command it cannot run
      return;
    }
    state[i] = LocalState::running;
    ++running;
  }

  // Reaps whatever ended; returns whether anything did.
  bool reap() {
    bool changed = false;
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      if (state[i] != LocalState::running) continue;
      const auto code = wait_nohang(pids[i]);
      if (!code) continue;
      exit_codes[i] = *code;
      state[i] = *code == 0 ? LocalState::done : LocalState::failed;
      --running;
      changed = true;
    }
    return changed;
  }

  LocalProgress progress() const {
    LocalProgress p;
    p.total = jobs.size();
    for (LocalState s : state) {
      p.done += s == LocalState::done;
      p.failed += s == LocalState::failed;
      p.blocked += s == LocalState::blocked;
      p.running += s == LocalState::running;
    }
    return p;
  }
};

}  // namespace

std::vector<int> run_local_graph(const std::vector<LocalJob>& jobs, int max_processes,
                                 const std::function<void(const LocalProgress&)>& on_change) {
  if (max_processes < 1) throw Error(ErrorKind::usage, "--jobs", "must be at least 1");
  for (std::size_t i = 0; i < jobs.size(); ++i)
    for (std::size_t a : jobs[i].after)
      if (a >= i) throw Error(ErrorKind::internal, "run_local_graph", "a job waits for a later one");
  Pool pool(jobs);
  const auto report = [&] {
    if (on_change) on_change(pool.progress());
  };
  for (;;) {
    bool changed = false;
    for (std::size_t i = 0; i < jobs.size() && pool.running < static_cast<std::size_t>(max_processes); ++i) {
      if (pool.state[i] != LocalState::waiting || !pool.ready(i)) continue;
      pool.start(i);
      changed = true;
    }
    // Jobs behind a failure were marked blocked by ready(); those past the pool's limit are not
    // looked at until a slot frees, so sweep once more for the count.
    for (std::size_t i = 0; i < jobs.size(); ++i)
      if (pool.state[i] == LocalState::waiting) pool.ready(i);
    if (changed) report();
    if (pool.running == 0) {
      bool startable = false;
      for (std::size_t i = 0; i < jobs.size(); ++i) startable |= pool.state[i] == LocalState::waiting && pool.ready(i);
      if (!startable) break;
      continue;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (pool.reap()) report();
  }
  return pool.exit_codes;
}

}  // namespace facecap::batch
