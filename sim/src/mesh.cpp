#include "facecap/sim/mesh.h"

#include <Eigen/Geometry>
#include <map>

#include "facecap/blend/gltf.h"
#include "facecap/blend/mesh.h"
#include "facecap/sim/raster.h"

namespace facecap::sim {

void TriMesh::compute_normals() {
  if (positions.empty()) {
    normals.clear();
    return;
  }
  Eigen::Matrix3Xf unit;
  blend::compute_normals(Eigen::Map<const Eigen::Matrix3Xf>(positions.front().data(), 3, static_cast<Eigen::Index>(positions.size())),
                         triangle_columns(triangles), &unit);
  normals.resize(positions.size());
  // A vertex without area around it still needs a direction for shading: the camera's axis.
  for (std::size_t i = 0; i < normals.size(); ++i) {
    const auto n = unit.col(static_cast<Eigen::Index>(i));
    normals[i] = n.isZero(0) ? Eigen::Vector3f(0, 0, 1) : Eigen::Vector3f(n);
  }
}

TriMesh TriMesh::subdivided() const {
  TriMesh out;
  out.positions = positions;
  out.uvs = uvs;
  std::map<std::pair<int, int>, int> midpoint;
  auto mid = [&](int a, int b) {
    const auto key = std::minmax(a, b);
    const auto it = midpoint.find(key);
    if (it != midpoint.end()) return it->second;
    const int index = static_cast<int>(out.positions.size());
    out.positions.push_back(0.5f * (positions[a] + positions[b]));
    if (!uvs.empty()) out.uvs.push_back(0.5f * (uvs[a] + uvs[b]));
    midpoint.emplace(key, index);
    return index;
  };
  out.triangles.reserve(triangles.size() * 4);
  for (const auto& t : triangles) {
    const int ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
    // Corner triangles first, in corner order, then the middle one: subdivided_triangle() in
    // subject.cpp relies on this order to carry barycentric coordinates down a level.
    out.triangles.emplace_back(t[0], ab, ca);
    out.triangles.emplace_back(ab, t[1], bc);
    out.triangles.emplace_back(ca, bc, t[2]);
    out.triangles.emplace_back(ab, bc, ca);
  }
  out.compute_normals();
  return out;
}

TriMesh load_glb_mesh(const std::filesystem::path& path) {
  // The project's one glTF reader (blend/gltf.h) checks the file; the normals are the rig's own.
  const blend::Mesh read = blend::read_glb_mesh(path).mesh;
  TriMesh mesh;
  mesh.positions.reserve(static_cast<std::size_t>(read.vertex_count()));
  mesh.uvs.reserve(static_cast<std::size_t>(read.vertex_count()));
  for (int i = 0; i < read.vertex_count(); ++i) {
    mesh.positions.emplace_back(read.positions.col(i));
    mesh.uvs.emplace_back(read.uvs.col(i));
  }
  mesh.triangles.reserve(static_cast<std::size_t>(read.triangle_count()));
  for (int t = 0; t < read.triangle_count(); ++t) mesh.triangles.emplace_back(read.triangles.col(t));
  mesh.compute_normals();
  return mesh;
}

}  // namespace facecap::sim
