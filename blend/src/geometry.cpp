#include "facecap/blend/geometry.h"

#include "facecap/blend/model.h"
#include "facecap/blend/weights.h"

namespace facecap::blend {

GeometryBlender::GeometryBlender(const Model& model) : neutral_(model.neutral_mesh()) {
  deltas_.reserve(model.targets.size());
  for (const Face& face : model.targets) deltas_.push_back(face.positions - model.neutral.positions);
}

void GeometryBlender::blend_positions(std::span<const float> weights, Eigen::Matrix3Xf* out) const {
  check_weights(weights, deltas_.size());
  *out = neutral_.positions;  // no allocation when the size already matches
  for (std::size_t i = 0; i < deltas_.size(); ++i) {
    if (weights[i] == 0.0f) continue;
    // Eigen vectorises this over the contiguous 3xN array.
    out->noalias() += weights[i] * deltas_[i];
  }
}

void GeometryBlender::blend(std::span<const float> weights, Mesh* out) const {
  blend_positions(weights, &out->positions);
  out->triangles = neutral_.triangles;  // no allocation when the sizes already match
  out->uvs = neutral_.uvs;
  compute_normals(out->positions, out->triangles, &out->normals);
}

Mesh GeometryBlender::blend(std::span<const float> weights) const {
  Mesh out;
  blend(weights, &out);
  return out;
}

}  // namespace facecap::blend
