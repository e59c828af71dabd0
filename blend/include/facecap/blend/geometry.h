#pragma once
// Geometry blending: v = v_n + sum_i R_i (v_i - v_n), R_i in [0, 1], for base faces and visemes
// alike, then the vertex normals recomputed from the blended positions. The model's parts
// (eyeballs, mouth interior: part.h) blend by the same rule with the same weights.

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

  int target_count() const { return static_cast<int>(face_.deltas.size()); }

  // Positions only. `weights` has one entry per model target; throws facecap::Error (usage) for
  // a weight outside [0, 1] (check_weights). Zero weights are skipped.
  void blend_positions(std::span<const float> weights, Eigen::Matrix3Xf* out) const;

  // Positions and recomputed normals, with the shared uvs and triangles.
  void blend(std::span<const float> weights, Mesh* out) const;
  Mesh blend(std::span<const float> weights) const;

  int part_count() const { return static_cast<int>(parts_.size()); }
  // Part `part` (model.parts order) blended with the same weights, normals recomputed.
  void blend_part(int part, std::span<const float> weights, Mesh* out) const;
  // Every part blended, in model.parts order.
  std::vector<Mesh> blend_parts(std::span<const float> weights) const;

 private:
  // A neutral shape and its targets' displacements: the face, or one part.
  struct Shape {
    Mesh neutral;
    std::vector<Eigen::Matrix3Xf> deltas;
    void blend(std::span<const float> weights, Mesh* out) const;
  };
  Shape face_;
  std::vector<Shape> parts_;
};

}  // namespace facecap::blend
