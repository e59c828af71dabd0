#include "facecap/core/assets.h"
#include "facecap/sim/subject.h"

namespace facecap::sim {

SubjectOptions subject_files(const std::filesystem::path& asset_dir) {
  const std::filesystem::path scan = "face/leeperrysmith-head/LeePerrySmith.glb";
  const std::filesystem::path landmarks = "face/leeperrysmith-head/reference_landmarks.pts";
  SubjectOptions so;
  so.scan_dir = (asset_dir.empty() ? asset_path(scan) : asset_dir / scan).parent_path();
  so.landmark_annotation = asset_dir.empty() ? asset_path(landmarks) : asset_dir / landmarks;
  return so;
}

}  // namespace facecap::sim
