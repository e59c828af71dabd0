#include "part_geometry.h"

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "facecap/core/error.h"

namespace facecap::fusion {

void check_vertex_count(const StandardWireframe& wireframe, const Eigen::Matrix3Xf& positions, const std::string& who) {
  if (positions.cols() != wireframe.vertex_count() || !positions.allFinite()) {
    throw Error(ErrorKind::inconsistent, who,
                "the mesh has " + std::to_string(positions.cols()) + " vertices (finite ones needed), the wireframe " +
                    std::to_string(wireframe.vertex_count()));
  }
}

Eigen::Matrix3Xd gather(const Eigen::Matrix3Xf& positions, const std::vector<int>& vertices) {
  Eigen::Matrix3Xd out(3, static_cast<Eigen::Index>(vertices.size()));
  for (std::size_t i = 0; i < vertices.size(); ++i) out.col(static_cast<Eigen::Index>(i)) = positions.col(vertices[i]).cast<double>();
  return out;
}

Eigen::Vector3d mean_outward_normal(const StandardWireframe& wireframe, const Eigen::Matrix3Xf& positions, FaceRegion region) {
  Eigen::Matrix3Xf normals;
  blend::compute_normals(positions, wireframe.mesh.triangles, &normals);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int v : wireframe.vertices_in(region)) mean += normals.col(v).cast<double>();
  return mean.normalized();
}

Rigid3d rigid_motion(const Eigen::Matrix3Xf& from, const Eigen::Matrix3Xf& to, const std::vector<int>& vertices) {
  const Eigen::Matrix4d m = Eigen::umeyama(gather(from, vertices), gather(to, vertices), false);
  return Rigid3d(Eigen::Quaterniond(Eigen::Matrix3d(m.topLeftCorner<3, 3>())), m.topRightCorner<3, 1>());
}

void orient_triangles(blend::Mesh* mesh, const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& outward) {
  for (int t = 0; t < mesh->triangle_count(); ++t) {
    const Eigen::Vector3d a = mesh->positions.col(mesh->triangles(0, t)).cast<double>();
    const Eigen::Vector3d b = mesh->positions.col(mesh->triangles(1, t)).cast<double>();
    const Eigen::Vector3d c = mesh->positions.col(mesh->triangles(2, t)).cast<double>();
    if ((b - a).cross(c - a).dot(outward((a + b + c) / 3)) < 0) std::swap(mesh->triangles(1, t), mesh->triangles(2, t));
  }
}

blend::Mesh polar_grid_mesh(const std::vector<double>& ring_rho, int segments,
                            const std::function<Eigen::Vector3d(const Eigen::Vector2d&)>& surface,
                            const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& outward) {
  const int rings = static_cast<int>(ring_rho.size());
  blend::Mesh mesh;
  mesh.positions.resize(3, 1 + rings * segments);
  mesh.uvs.resize(2, 1 + rings * segments);
  mesh.uvs.col(0) = Eigen::Vector2f(0.5f, 0.5f);
  mesh.positions.col(0) = surface(Eigen::Vector2d(0.5, 0.5)).cast<float>();
  for (int k = 0; k < rings; ++k) {
    for (int j = 0; j < segments; ++j) {
      const double phi = 2 * std::numbers::pi * j / segments;
      const Eigen::Vector2d uv(0.5 + 0.5 * ring_rho[static_cast<std::size_t>(k)] * std::cos(phi),
                               0.5 + 0.5 * ring_rho[static_cast<std::size_t>(k)] * std::sin(phi));
      mesh.uvs.col(1 + k * segments + j) = uv.cast<float>();
      mesh.positions.col(1 + k * segments + j) = surface(uv).cast<float>();
    }
  }
  auto at = [&](int k, int j) { return 1 + k * segments + (j % segments); };
  std::vector<Eigen::Vector3i> tris;
  for (int j = 0; j < segments; ++j) tris.emplace_back(0, at(0, j), at(0, j + 1));
  for (int k = 0; k + 1 < rings; ++k) {
    for (int j = 0; j < segments; ++j) {
      tris.emplace_back(at(k, j), at(k + 1, j), at(k + 1, j + 1));
      tris.emplace_back(at(k, j), at(k + 1, j + 1), at(k, j + 1));
    }
  }
  mesh.triangles.resize(3, static_cast<Eigen::Index>(tris.size()));
  for (std::size_t t = 0; t < tris.size(); ++t) mesh.triangles.col(static_cast<Eigen::Index>(t)) = tris[t];
  orient_triangles(&mesh, outward);
  blend::compute_normals(mesh.positions, mesh.triangles, &mesh.normals);
  return mesh;
}

}  // namespace facecap::fusion
