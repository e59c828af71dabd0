#pragma once
// The wireframe's uniform (umbrella) Laplacian, each vertex minus the mean of its edge neighbours:
// the fitting fills the vertices the scan does not see with it.

#include <vector>

#include <Eigen/Core>

namespace facecap::fusion {

// Each vertex's edge neighbours, sorted, for `vertex_count` vertices.
std::vector<std::vector<int>> vertex_neighbours(const Eigen::Ref<const Eigen::Matrix3Xi>& triangles, int vertex_count);

// `values` with the entries where `known` is false replaced by the harmonic interpolation of the
// known ones (the umbrella Laplacian of the result is zero at every unknown vertex). An unknown
// vertex with no path to a known one keeps the mean of the known values. Throws facecap::Error
// (inconsistent) when no value is known.
Eigen::VectorXd harmonic_fill(const Eigen::VectorXd& values, const std::vector<bool>& known,
                              const std::vector<std::vector<int>>& neighbours);

}  // namespace facecap::fusion
