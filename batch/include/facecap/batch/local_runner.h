#pragma once
// A job graph run on this machine: at most N processes at once, each started once every job it
// waits for has succeeded; a job whose prerequisite failed is not started (blocked), and the
// other branches carry on.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace facecap::batch {

struct LocalJob {
  std::vector<std::string> argv;
  std::filesystem::path log;        // stdout and stderr, appended
  std::vector<std::size_t> after;   // indices of the jobs that must succeed first
};

enum class LocalState { waiting, running, done, failed, blocked };

struct LocalProgress {
  std::size_t done = 0, failed = 0, blocked = 0, running = 0, total = 0;
};

// Runs every job; returns each one's exit code (-1 for a blocked job, which never ran). Throws
// facecap::Error (usage) for a pool of fewer than one process, (internal) for a job waiting on a
// later one. `on_change` is called whenever a job starts or ends.
std::vector<int> run_local_graph(const std::vector<LocalJob>& jobs, int max_processes,
                                 const std::function<void(const LocalProgress&)>& on_change = {});

}  // namespace facecap::batch
