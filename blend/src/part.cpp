#include "facecap/blend/part.h"

namespace facecap::blend {

std::string validate_part(const Part& part, std::size_t target_count) {
  const std::string who = "part '" + part.name + "'";
  if (const std::string why = part.mesh.validate(); !why.empty()) return who + ": mesh " + why;
  if (part.mesh.vertex_count() == 0 || part.mesh.triangle_count() == 0) return who + " has an empty mesh";
  if (part.texture.empty() || part.texture.type() != CV_8UC3) return who + " needs an 8-bit RGB texture";
  if (part.target_positions.size() != target_count) {
    return who + " has " + std::to_string(part.target_positions.size()) + " placements, the model has " +
           std::to_string(target_count) + " targets";
  }
  for (const Eigen::Matrix3Xf& p : part.target_positions) {
    if (p.cols() != part.mesh.positions.cols()) return who + ": a placement's vertex count differs from its mesh's";
    if (!p.allFinite()) return who + ": a placement has a non-finite position";
  }
  return {};
}

}  // namespace facecap::blend
