#include "facecap/blend/geometry.h"

#include "facecap/blend/model.h"
#include "facecap/blend/weights.h"

namespace facecap::blend {

namespace {

void mix_deltas(const Eigen::Matrix3Xf& neutral, const std::vector<Eigen::Matrix3Xf>& deltas, std::span<const float> weights,
                Eigen::Matrix3Xf* out) {
  check_weights(weights, deltas.size());
  *out = neutral;  // no allocation when the size already matches
  for (std::size_t i = 0; i < deltas.size(); ++i) {
    if (weights[i] == 0.0f) continue;
    // Eigen vectorises this over the contiguous 3xN array.
    out->noalias() += weights[i] * deltas[i];
  }
}

}  // namespace

GeometryBlender::GeometryBlender(const Model& model) : face_{model.neutral_mesh(), {}} {
  face_.deltas.reserve(model.targets.size());
  for (const Face& face : model.targets) face_.deltas.push_back(face.positions - model.neutral.positions);
  for (const Part& part : model.parts) {
    Shape shape{part.mesh, {}};
    for (const Eigen::Matrix3Xf& p : part.target_positions) shape.deltas.push_back(p - part.mesh.positions);
    parts_.push_back(std::move(shape));
  }
}

void GeometryBlender::blend_positions(std::span<const float> weights, Eigen::Matrix3Xf* out) const {
  mix_deltas(face_.neutral.positions, face_.deltas, weights, out);
}

void GeometryBlender::Shape::blend(std::span<const float> weights, Mesh* out) const {
  mix_deltas(neutral.positions, deltas, weights, &out->positions);
  out->triangles = neutral.triangles;
  out->uvs = neutral.uvs;
  compute_normals(out->positions, out->triangles, &out->normals);
}

void GeometryBlender::blend_part(int part, std::span<const float> weights, Mesh* out) const {
  parts_.at(static_cast<std::size_t>(part)).blend(weights, out);
}

std::vector<Mesh> GeometryBlender::blend_parts(std::span<const float> weights) const {
  std::vector<Mesh> out(parts_.size());
  for (std::size_t i = 0; i < parts_.size(); ++i) parts_[i].blend(weights, &out[i]);
  return out;
}

void GeometryBlender::blend(std::span<const float> weights, Mesh* out) const { face_.blend(weights, out); }

Mesh GeometryBlender::blend(std::span<const float> weights) const {
  Mesh out;
  blend(weights, &out);
  return out;
}

}  // namespace facecap::blend
