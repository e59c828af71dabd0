#pragma once
// OUT/batch.json: what a batch submitted, so that `status` and `retry` find its sessions, its
// stages and their jobs again (docs/formats.md, "Batch record"). Written atomically after every
// submission.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "facecap/batch/job_graph.h"

namespace facecap::batch {

enum class Scheduler { slurm, local };

// The latest job of one stage. Slurm: the job id ("123", or "124_3" for a take's array task).
// Local: the finished process's exit code.
struct JobRecord {
  Stage stage;
  std::string job_id;          // Slurm's; empty for local jobs
  std::string script;          // the batch script, relative to OUT (Slurm)
  int exit_code = -1;          // local: the process's exit code; -1 when it did not run
  int submissions = 0;         // how many times the stage was submitted (1 + retries)
};

struct SessionRecord {
  SessionJobs session;
  std::vector<JobRecord> jobs;  // one per stage, in SessionJobs::all_stages() order
  JobRecord* job(const Stage& stage);
  const JobRecord* job(const Stage& stage) const;
};

struct BatchRecord {
  Scheduler scheduler = Scheduler::local;
  std::filesystem::path out;   // absolute
  std::string facecap;         // the executable every stage runs
  std::string partition;       // Slurm's partition; empty for the cluster's default
  int throttle = 0;            // Slurm: at most this many takes of a session at once
  int jobs = 0;                // local: the pool's size
  std::vector<SessionRecord> sessions;

  nlohmann::json to_json() const;
};

// Writes OUT/batch.json atomically (core/file_io.h).
void write_batch_record(const BatchRecord& record);
// Reads OUT/batch.json. Throws facecap::Error: file_not_found when OUT holds no batch, malformed.
BatchRecord read_batch_record(const std::filesystem::path& out);

const char* to_string(Scheduler scheduler);

}  // namespace facecap::batch
