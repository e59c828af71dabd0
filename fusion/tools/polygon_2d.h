#pragma once
// Point-in-polygon for the derivation's planar tests (the UV layout, the frontal view).

#include <Eigen/Core>
#include <vector>

namespace facecap::fusion::tools {

// Even-odd rule: a horizontal ray from the point crosses the polygon's edges an odd number of times.
inline bool inside_polygon(const Eigen::Vector2f& p, const std::vector<Eigen::Vector2f>& polygon) {
  bool inside = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Eigen::Vector2f& a = polygon[i];
    const Eigen::Vector2f& b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      inside = !inside;
  }
  return inside;
}

}  // namespace facecap::fusion::tools
