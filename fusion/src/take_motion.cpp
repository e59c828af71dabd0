#include "facecap/fusion/take_motion.h"

#include "part_geometry.h"

namespace facecap::fusion {

TakeMotion take_motion(const StandardWireframe& wireframe, const Eigen::Matrix3Xf& neutral, const Eigen::Matrix3Xf& target) {
  check_vertex_count(wireframe, neutral, "take motion");
  check_vertex_count(wireframe, target, "take motion");
  std::vector<int> rigid;
  for (const auto& [name, vertices] : wireframe.rigid_regions) rigid.insert(rigid.end(), vertices.begin(), vertices.end());
  TakeMotion m;
  m.target_from_neutral_head = rigid_motion(neutral, target, rigid);
  m.target_from_neutral_jaw = rigid_motion(neutral, target, wireframe.vertices_in(FaceRegion::chin));
  return m;
}

}  // namespace facecap::fusion
