#pragma once
// Geometry blending: v = v_n + sum_i R_i (v_i - v_n), R_i in [0, 1], for base faces and visemes
// alike, then the vertex normals recomputed from the blended positions.

#include <span>
#include <vector>

#include "facecap/blend/mesh.h"

namespace facecap::blend {

struct Model;

// Holds the targets' displacements v_i - v_n so that each blend reads one array per non-zero
// weight. Copies what it needs from the model (does not keep a reference). A blend allocates
// nothing when `out` already has the model's size; blends on different outputs may run on
// different threads at once.
class GeometryBlender {
 public:
  explicit GeometryBlender(const Model& model);

  int target_count() const { return static_cast<int>(deltas_.size()); }

  // Positions only. `weights` has one entry per model target; throws facecap::Error (usage) for
  // a weight outside [0, 1] (check_weights). Zero weights are skipped.
  void blend_positions(std::span<const float> weights, Eigen::Matrix3Xf* out) const;

  // Positions and recomputed normals, with the shared uvs and triangles.
  void blend(std::span<const float> weights, Mesh* out) const;
  Mesh blend(std::span<const float> weights) const;

 private:
  Mesh neutral_;
  std::vector<Eigen::Matrix3Xf> deltas_;
};

}  // namespace facecap::blend
