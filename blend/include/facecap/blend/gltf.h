#pragma once
// glTF 2.0 binary (.glb) meshes through tinygltf: writing a model's basefaces.glb (the neutral
// mesh with one morph target per base face and viseme, named in mesh.extras.targetNames, the
// convention Blender and three.js read) and reading a glTF mesh back (the model's own file, or a
// scanned head such as the LeePerrySmith test subject).

#include <filesystem>
#include <string>
#include <vector>

#include "facecap/blend/mesh.h"

namespace facecap::blend {

struct Model;

struct GltfMesh {
  Mesh mesh;                                   // the base (first primitive of the first mesh)
  std::vector<std::string> target_names;       // mesh.extras.targetNames, when present
  std::vector<Eigen::Matrix3Xf> target_deltas; // morph target POSITION displacements
  std::vector<float> default_weights;          // mesh.weights, when present
  std::vector<std::string> mesh_names;         // the names of all the file's meshes, in order
};

// Reads the first primitive of the first mesh (triangles; POSITION, TEXCOORD_0, optional NORMAL;
// indices of any unsigned type) and its morph targets. Node transforms are not applied.
// Throws facecap::Error: file_not_found, malformed (what is missing or of the wrong type).
GltfMesh read_glb_mesh(const std::filesystem::path& path);

// The bytes of basefaces.glb for a model: positions and normals in metres (rig frame), UVs, the
// neutral's texture embedded as PNG, one morph target per model target (POSITION and NORMAL
// deltas); then each of the model's parts as a mesh of its own (its texture, the same morph target
// names) on a child node of the face's. Throws facecap::Error (internal) if tinygltf cannot
// serialise.
std::string format_basefaces_glb(const Model& model);

}  // namespace facecap::blend
