#include "facecap/sim/mesh.h"

#include <Eigen/Geometry>
#include <map>

#include "facecap/blend/gltf.h"

namespace facecap::sim {

void TriMesh::compute_normals() {
  normals.assign(positions.size(), Eigen::Vector3f::Zero());
  for (const auto& t : triangles) {
    // The cross product's length is twice the area: larger faces weigh more, as they should.
    const Eigen::Vector3f n = (positions[t[1]] - positions[t[0]]).cross(positions[t[2]] - positions[t[0]]);
    for (int k = 0; k < 3; ++k) normals[t[k]] += n;
  }
  for (auto& n : normals) {
    const float len = n.norm();
    n = len > 0 ? Eigen::Vector3f(n / len) : Eigen::Vector3f(0, 0, 1);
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
