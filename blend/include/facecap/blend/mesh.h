#pragma once
// A triangle mesh with one texture coordinate per vertex: the shape every target of a base-face
// model shares (one topology), and the one mesh type of the project (the virtual rig draws its
// subject and boards as this Mesh too); plus OBJ reading and writing, normal recomputation and
// midpoint subdivision.
//
// Positions are in metres in the rig frame (the photo camera's frame: x right, y down, z forward).
// Texture coordinates follow glTF: u to the right, v downwards, (0, 0) the top-left corner of the
// texture image and (1, 1) its bottom-right corner, so texture pixel (x, y) (centre convention of
// docs/architecture.md) is at (u * width - 0.5, v * height - 0.5). OBJ files store v upwards; the OBJ
// reader and writer flip it.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <string>

namespace facecap::blend {

struct Mesh {
  Eigen::Matrix3Xf positions;  // one column per vertex, metres
  Eigen::Matrix3Xf normals;    // unit vertex normals, one column per vertex (may be empty)
  Eigen::Matrix2Xf uvs;        // one column per vertex
  Eigen::Matrix3Xi triangles;  // vertex indices, counter-clockwise seen from outside

  int vertex_count() const { return static_cast<int>(positions.cols()); }
  int triangle_count() const { return static_cast<int>(triangles.cols()); }

  // Empty when the mesh is usable: matching column counts, indices in range, finite values.
  std::string validate() const;
};

// Area-weighted vertex normals from the triangles (a vertex no triangle touches gets (0, 0, 0)):
// the project's one normal computation. `normals` is resized to match `positions`. Runs in
// O(vertices + triangles), no allocation when `normals` already has the right size.
void compute_normals(const Eigen::Ref<const Eigen::Matrix3Xf>& positions, const Eigen::Ref<const Eigen::Matrix3Xi>& triangles,
                     Eigen::Matrix3Xf* normals);

// Midpoint subdivision: every triangle becomes four; positions and uvs interpolate linearly, so a
// point given by barycentric coordinates on `mesh` lies on the result unchanged. The vertices of
// `mesh` keep their indices (its triangles index the result's first vertices directly) and the edge
// midpoints follow, in the order the triangles first reach each edge. Triangle t becomes triangles
// 4t..4t+3: the corner triangles (a, ab, ca), (ab, b, bc), (ca, bc, c), then the middle one
// (ab, bc, ca). Normals are recomputed when `mesh` has them.
Mesh subdivided(const Mesh& mesh);

// Reads the OBJ subset write_obj writes: `v x y z`, `vt u v`, `vn x y z`, triangles `f a/a/a`
// with one index per vertex for position and texture coordinate (what a shared topology needs).
// Comments, `o`, `g`, `s`, `usemtl`, `mtllib` are ignored. Throws facecap::Error: file_not_found,
// malformed (naming the file and line).
Mesh read_obj(const std::filesystem::path& path);
Mesh parse_obj(const std::string& text, const std::string& source_name);

// Writes `mesh` as OBJ atomically. With a non-empty `texture_file`, a material library
// NAME.mtl is written beside it whose map_Kd names `texture_file` (relative to the OBJ's folder),
// so that viewers show the mesh textured. Throws facecap::Error (io).
void write_obj(const Mesh& mesh, const std::filesystem::path& path, const std::string& texture_file = {});
std::string format_obj(const Mesh& mesh, const std::string& mtl_file = {});

}  // namespace facecap::blend
