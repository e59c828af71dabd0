#include "mesh_laplacian.h"

#include <algorithm>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include "facecap/core/error.h"

namespace facecap::fusion {

std::vector<std::vector<int>> vertex_neighbours(const Eigen::Ref<const Eigen::Matrix3Xi>& triangles, int vertex_count) {
  std::vector<std::vector<int>> neighbours(vertex_count);
  for (Eigen::Index t = 0; t < triangles.cols(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const int a = triangles(k, t), b = triangles((k + 1) % 3, t);
      neighbours[a].push_back(b);
      neighbours[b].push_back(a);
    }
  }
  for (auto& list : neighbours) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  return neighbours;
}

Eigen::VectorXd harmonic_fill(const Eigen::VectorXd& values, const std::vector<bool>& known,
                              const std::vector<std::vector<int>>& neighbours) {
  const int n = static_cast<int>(values.size());
  std::vector<int> unknown_index(n, -1);
  int unknowns = 0;
  double known_sum = 0;
  for (int i = 0; i < n; ++i) {
    if (known[i]) known_sum += values[i];
    else unknown_index[i] = unknowns++;
  }
  if (unknowns == n) throw Error(ErrorKind::inconsistent, "harmonic fill", "no vertex has a known value");
  Eigen::VectorXd result = values;
  if (unknowns == 0) return result;
  const double known_mean = known_sum / (n - unknowns);
  // One row per unknown vertex: deg * x_i - sum of unknown neighbours = sum of known neighbours;
  // an isolated unknown vertex gets x_i = the known mean (a small tie keeps islands solvable).
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(unknowns);
  constexpr double kTie = 1e-6;
  for (int i = 0; i < n; ++i) {
    const int row = unknown_index[i];
    if (row < 0) continue;
    entries.emplace_back(row, row, static_cast<double>(neighbours[i].size()) + kTie);
    rhs[row] += kTie * known_mean;
    for (const int j : neighbours[i]) {
      if (unknown_index[j] >= 0) entries.emplace_back(row, unknown_index[j], -1.0);
      else rhs[row] += values[j];
    }
  }
  Eigen::SparseMatrix<double> system(unknowns, unknowns);
  system.setFromTriplets(entries.begin(), entries.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(system);
  if (solver.info() != Eigen::Success) throw Error(ErrorKind::internal, "harmonic fill", "the Laplacian system does not factor");
  const Eigen::VectorXd solution = solver.solve(rhs);
  for (int i = 0; i < n; ++i)
    if (unknown_index[i] >= 0) result[i] = solution[unknown_index[i]];
  return result;
}

}  // namespace facecap::fusion
