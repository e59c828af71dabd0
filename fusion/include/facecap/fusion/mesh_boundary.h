#pragma once
// The open boundaries of a triangle mesh: the edges only one triangle uses, chained into loops.

#include <Eigen/Core>
#include <vector>

namespace facecap::fusion {

// Every boundary loop of `triangles` (vertex indices, one column per triangle, consistently
// wound): each loop lists its vertices in the direction its triangles run the boundary edges,
// starting at the loop's smallest vertex index; loops are ordered by that vertex. Throws
// facecap::Error (inconsistent) when a vertex starts two boundary edges (the mesh is not a
// manifold with boundary there) or an edge is used twice in the same direction.
std::vector<std::vector<int>> boundary_loops(const Eigen::Ref<const Eigen::Matrix3Xi>& triangles);

// True when every consecutive pair of `loop` (the last back to the first) is a boundary edge of
// `triangles` run in that direction, and the loop has at least three vertices.
bool is_boundary_loop(const Eigen::Ref<const Eigen::Matrix3Xi>& triangles, const std::vector<int>& loop);

}  // namespace facecap::fusion
