#include "facecap/batch/stage_resources.h"

#include <cstdio>

namespace facecap::batch {

// A quick-plan session of 1280x1024 photos built in one process took 294 s and 2.2 GB at most
// (docs/cluster.md, "Resources"); a single stage does a part of that work, so each limit is that
// whole build's figure with a margin of about three for a slower or busier node.
StageResources stage_resources(StageKind kind) {
  switch (kind) {
    case StageKind::neutral: return {20, 4096, 2};
    case StageKind::take: return {20, 4096, 2};
    case StageKind::assemble: return {20, 4096, 2};
  }
  return {20, 4096, 2};
}

std::string slurm_time(int minutes) {
  char text[32];
  std::snprintf(text, sizeof text, "%d:%02d:00", minutes / 60, minutes % 60);
  return text;
}

}  // namespace facecap::batch
