#pragma once
// How a batch is doing: every session's stages from the files on disk (a stage's result is the
// truth once it is there) and, for the ones without a result, from Slurm (squeue, scontrol) or the
// local run's exit codes, with the line a failed stage's log ends on.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "facecap/batch/batch_record.h"

namespace facecap::batch {

enum class StageState { waiting, running, done, failed, cancelled, blocked };
const char* to_string(StageState state);
// Whether a stage in this state still moves without anyone's help.
bool active(StageState state);

struct StageStatus {
  Stage stage;
  StageState state = StageState::waiting;
  std::string job_id;
  std::string detail;  // Slurm's state and reason, or the error line of the stage's log
};

struct SessionStatus {
  std::string name;
  std::filesystem::path model;
  StageState state = StageState::waiting;  // done, failed (a stage failed or was cancelled), running, waiting
  std::string message;                     // for a failed session: which stage, and why
  std::vector<StageStatus> stages;
};

struct BatchStatus {
  Scheduler scheduler = Scheduler::local;
  std::vector<SessionStatus> sessions;
  std::size_t done() const;
  std::size_t failed() const;
  // Nothing left waiting or running: every session is done or failed.
  bool finished() const;
  nlohmann::json to_json() const;
  std::string text() const;
};

// Asks Slurm only for a Slurm batch, and only about stages without a result on disk.
BatchStatus batch_status(const BatchRecord& record);

}  // namespace facecap::batch
