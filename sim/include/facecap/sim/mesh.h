#pragma once
// Triangle meshes as the virtual rig draws them: positions in metres, texture coordinates with
// (0, 0) at the top-left corner of the texture image (glTF's convention), per-vertex normals.

#include <Eigen/Core>
#include <filesystem>
#include <opencv2/core.hpp>
#include <vector>

namespace facecap::sim {

struct TriMesh {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector2f> uvs;  // one per position (may be empty for untextured meshes)
  std::vector<Eigen::Vector3i> triangles;
  std::vector<Eigen::Vector3f> normals;  // filled by compute_normals()

  // Area-weighted vertex normals, pointing out of the surface (counter-clockwise winding as glTF),
  // computed by blend::compute_normals; a vertex without area around it gets (0, 0, 1).
  void compute_normals();
  // Midpoint subdivision: every triangle becomes four; positions and uvs interpolate linearly, so
  // a point given by barycentric coordinates on the coarse mesh lies on the fine one unchanged.
  TriMesh subdivided() const;
};

// The first mesh primitive of a glTF binary (POSITION, TEXCOORD_0, indices), in the file's units.
// Throws facecap::Error: file_not_found, malformed (not glTF, no triangles, missing attributes).
TriMesh load_glb_mesh(const std::filesystem::path& path);

}  // namespace facecap::sim
