#include "facecap/fusion/mesh_boundary.h"

#include <map>
#include <set>
#include <string>

#include "facecap/core/error.h"

namespace facecap::fusion {
namespace {

// Directed edges used once whose reverse no triangle uses: the boundary, as start -> end.
std::map<int, int> boundary_edges(const Eigen::Ref<const Eigen::Matrix3Xi>& triangles) {
  std::set<std::pair<int, int>> directed;
  for (Eigen::Index t = 0; t < triangles.cols(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const std::pair<int, int> edge{triangles(k, t), triangles((k + 1) % 3, t)};
      if (!directed.insert(edge).second) {
        throw Error(ErrorKind::inconsistent, "mesh",
                    "edge " + std::to_string(edge.first) + "-" + std::to_string(edge.second) +
                        " is used twice in the same direction (inconsistent winding)");
      }
    }
  }
  std::map<int, int> next;
  for (const auto& [a, b] : directed) {
    if (directed.count({b, a})) continue;
    if (!next.emplace(a, b).second) {
      throw Error(ErrorKind::inconsistent, "mesh", "vertex " + std::to_string(a) + " starts two boundary edges");
    }
  }
  return next;
}

}  // namespace

std::vector<std::vector<int>> boundary_loops(const Eigen::Ref<const Eigen::Matrix3Xi>& triangles) {
  std::map<int, int> next = boundary_edges(triangles);
  std::vector<std::vector<int>> loops;
  // The map is ordered, so each loop starts at its smallest vertex and loops come in that order.
  while (!next.empty()) {
    std::vector<int> loop;
    int v = next.begin()->first;
    while (true) {
      const auto it = next.find(v);
      if (it == next.end()) break;
      loop.push_back(v);
      v = it->second;
      next.erase(it);
    }
    if (v != loop.front()) {
      throw Error(ErrorKind::inconsistent, "mesh", "the boundary through vertex " + std::to_string(loop.front()) + " does not close");
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

bool is_boundary_loop(const Eigen::Ref<const Eigen::Matrix3Xi>& triangles, const std::vector<int>& loop) {
  if (loop.size() < 3) return false;
  const std::map<int, int> next = boundary_edges(triangles);
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const auto it = next.find(loop[i]);
    if (it == next.end() || it->second != loop[(i + 1) % loop.size()]) return false;
  }
  return true;
}

}  // namespace facecap::fusion
