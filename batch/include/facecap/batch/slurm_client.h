#pragma once
// Slurm through its commands only: sbatch --parsable to submit, squeue and scontrol to ask how
// jobs are doing (a minimal cluster keeps no accounting, so never sacct), scancel to stop. What
// Slurm itself knows about a job lasts until it forgets finished ones (MinJobAge); after that the
// files on disk are the record (batch_status.h).

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace facecap::batch {

// Whether this machine can submit: sbatch is on PATH.
bool slurm_installed();

// Submits `script` with the extra flags (--array, --dependency) and returns the job id. Throws
// facecap::Error (device_not_found) with sbatch's own line when it refuses.
std::string sbatch(const std::vector<std::string>& flags, const std::filesystem::path& script);

struct SlurmJobState {
  std::string state;   // PENDING, RUNNING, COMPLETED, FAILED, CANCELLED, TIMEOUT, NODE_FAIL, ...
  std::string reason;  // why it waits or ended: Dependency, DependencyNeverSatisfied, NonZeroExitCode ...
};

// What Slurm says of each of `job_ids` ("123", "124_3" for an array's task) that it still knows:
// squeue for the jobs in the queue (array tasks one by one), scontrol show job for the ones that
// left it. Ids it has forgotten are absent from the map.
std::map<std::string, SlurmJobState> query_jobs(const std::vector<std::string>& job_ids);

// The scontrol records of one `scontrol show job -o` output, by job id (array tasks as
// "ARRAY_TASK", a pending range "0-4%2" spread over its tasks). Exposed for its test.
std::map<std::string, SlurmJobState> parse_scontrol_jobs(const std::string& text);
// The same for `squeue -h -r -o %i|%T|%r` lines.
std::map<std::string, SlurmJobState> parse_squeue_jobs(const std::string& text);

// Cancels the jobs (scancel); ids Slurm no longer knows are ignored.
void scancel(const std::vector<std::string>& job_ids);

// The array's base id of "124_3" ("124"), or the id itself.
std::string base_job_id(const std::string& job_id);

}  // namespace facecap::batch
