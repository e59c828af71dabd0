#include "wireframe_opening.h"

#include <set>

#include "polygon_2d.h"

namespace facecap::fusion::tools {

const std::array<Opening, 3>& canonical_openings() {
  // MediaPipe's face-mesh contours of the inner lips and of the two eyes, in order around each;
  // the derivation checks that each is closed over by n - 2 triangles before it opens it.
  static const std::array<Opening, 3> openings = {{
      {"mouth", {78, 191, 80, 81, 82, 13, 312, 311, 310, 415, 308, 324, 318, 402, 317, 14, 87, 178, 88, 95}},
      {"eye_right", {33, 7, 163, 144, 145, 153, 154, 155, 133, 173, 157, 158, 159, 160, 161, 246}},
      {"eye_left", {263, 249, 390, 373, 374, 380, 381, 382, 362, 398, 384, 385, 386, 387, 388, 466}},
  }};
  return openings;
}

int remove_fill(blend::Mesh* mesh, const Opening& opening) {
  const std::set<int> on_ring(opening.ring.begin(), opening.ring.end());
  std::vector<Eigen::Vector2f> polygon;
  for (int v : opening.ring) polygon.push_back(mesh->uvs.col(v));
  std::vector<int> kept;
  for (int t = 0; t < mesh->triangle_count(); ++t) {
    const Eigen::Vector3i tri = mesh->triangles.col(t);
    const bool all_on_ring = on_ring.count(tri[0]) && on_ring.count(tri[1]) && on_ring.count(tri[2]);
    const Eigen::Vector2f centroid = (mesh->uvs.col(tri[0]) + mesh->uvs.col(tri[1]) + mesh->uvs.col(tri[2])) / 3.0f;
    if (!(all_on_ring && inside_polygon(centroid, polygon))) kept.push_back(t);
  }
  const int removed = mesh->triangle_count() - static_cast<int>(kept.size());
  Eigen::Matrix3Xi triangles(3, static_cast<Eigen::Index>(kept.size()));
  for (std::size_t i = 0; i < kept.size(); ++i) triangles.col(static_cast<Eigen::Index>(i)) = mesh->triangles.col(kept[i]);
  mesh->triangles = triangles;
  return removed;
}

}  // namespace facecap::fusion::tools
