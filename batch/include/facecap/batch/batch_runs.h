#pragma once
// Submitting a batch and retrying what failed, on Slurm or on this machine (docs/cluster.md).
// Either way only stages without a result on disk are run, so a retry redoes what failed or was
// cancelled and nothing that is done.

#include <filesystem>
#include <functional>
#include <string>

#include "facecap/batch/batch_record.h"
#include "facecap/batch/local_runner.h"

namespace facecap::batch {

struct SubmitOptions {
  std::filesystem::path sessions;  // the LIST file
  std::filesystem::path out;
  std::string facecap;             // the executable every stage runs (absolute)
  std::string partition;
  bool local = false;
  int jobs = 2;                    // local: the pool's size
  int throttle = 4;                // Slurm: at most this many takes of one session at once
  bool IsValid(std::string* why) const;
};

// Reads the list, asks each session for its stages, writes OUT/batch.json and the scripts, and
// submits the graph to Slurm (returns once submitted) or runs it here (returns when it is done).
// Throws facecap::Error: usage (options), file_not_found / malformed (the list, a session),
// device_not_found when Slurm is asked for and sbatch is not installed.
BatchRecord submit_batch(const SubmitOptions& options,
                         const std::function<void(const LocalProgress&)>& on_change = {});

// Submits again (or runs again, for a local batch) every stage of OUT's batch that has no result
// and is neither waiting nor running, with its dependencies on what is resubmitted with it; a
// Slurm job left pending behind a failure is cancelled first. Returns the updated record.
BatchRecord retry_batch(const std::filesystem::path& out,
                        const std::function<void(const LocalProgress&)>& on_change = {});

}  // namespace facecap::batch
