#pragma once
// The edges a midpoint-subdivided mesh inherits from its coarser levels. blend::subdivided (mesh.h)
// turns triangle t into 4t..4t+3 in a fixed order, so a mesh made by it (the standard wireframe is
// MediaPipe's mesh subdivided twice) carries its coarser levels in its triangle order: the
// pictures draw the coarse edges, along the fine vertices, where the fine ones would crowd into a
// wash. Internal to fusion's debug pictures.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace facecap::fusion::internal {

// How many times `triangles` is a blend::subdivided result of a coarser mesh: 0 when its triangles
// are not grouped by fours in subdivided()'s pattern, up to `max_levels`.
int subdivision_levels(const Eigen::Ref<const Eigen::Matrix3Xi>& triangles, int max_levels);

// Per fine triangle, which of its edges (bit k: corners k and k+1 mod 3) lie on an edge of the mesh
// `levels` subdivisions coarser; every bit set for levels = 0. `levels` must not exceed
// subdivision_levels(triangles, levels).
std::vector<std::uint8_t> coarse_edge_bits(const Eigen::Ref<const Eigen::Matrix3Xi>& triangles, int levels);

}  // namespace facecap::fusion::internal
