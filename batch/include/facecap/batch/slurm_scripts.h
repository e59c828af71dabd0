#pragma once
// The batch scripts facecap hands to sbatch: ordinary files under OUT/scripts/ that a lab's admin
// can read and run by hand (docs/cluster.md, "The scripts"): the #SBATCH lines, then the one
// facecap command of the stage. The takes of a session are one script over a job array, its task
// index picking the take.

#include <filesystem>
#include <string>

#include "facecap/batch/job_graph.h"

namespace facecap::batch {

struct ScriptOptions {
  std::string facecap;             // the executable, as every node finds it
  std::string partition;           // empty: the cluster's default
  std::filesystem::path out;       // the batch folder (absolute)
};

// The script's text for `kind` (neutral, take = the array over the session's takes, assemble).
std::string stage_script(const SessionJobs& session, StageKind kind, const ScriptOptions& options);

// OUT/scripts/NAME-KIND.sh, relative to OUT.
std::filesystem::path script_path(const SessionJobs& session, StageKind kind);

// Quotes `text` for the shell ('...' with embedded quotes escaped).
std::string shell_quote(const std::string& text);

}  // namespace facecap::batch
