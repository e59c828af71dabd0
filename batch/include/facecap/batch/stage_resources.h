#pragma once
// What a stage asks Slurm for: a time limit, memory and cores, from the stages' measured figures
// (docs/cluster.md, "Resources"). A limit too tight kills a good job; one too loose only delays
// the queue, so the figures carry a wide margin over what was measured at 1280x1024.

#include "facecap/batch/job_graph.h"

namespace facecap::batch {

struct StageResources {
  int minutes = 0;    // --time
  int memory_mb = 0;  // --mem
  int cpus = 1;       // --cpus-per-task
};

StageResources stage_resources(StageKind kind);

// Slurm's --time form of a number of minutes: "H:MM:00".
std::string slurm_time(int minutes);

}  // namespace facecap::batch
