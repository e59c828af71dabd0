#include "facecap/batch/stage_resources.h"

#include <cstdio>

namespace facecap::batch {

// A quick-plan session of 1280x1024 photos built in one process took 294 s and 2.2 GB at most
// (docs/cluster.md, "Resources"); a single stage does a part of that work, so each stage gets that
// whole build's figures with a margin of about four in time and two in memory, for a slower or
// busier node. One core each: the stages of a session run side by side instead.
StageResources stage_resources(StageKind) { return {20, 4096, 1}; }

std::string slurm_time(int minutes) {
  char text[32];
  std::snprintf(text, sizeof text, "%d:%02d:00", minutes / 60, minutes % 60);
  return text;
}

}  // namespace facecap::batch
