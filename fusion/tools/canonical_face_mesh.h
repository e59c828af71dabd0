#pragma once
// MediaPipe's canonical face mesh (canonical_face_model.obj, centimetres, y up, z towards the
// viewer) and its iBUG 68-point table, read into the standard wireframe's frame and units.

#include <array>
#include <filesystem>

#include "facecap/blend/mesh.h"

namespace facecap::fusion::tools {

// The mesh in metres, x the subject's left, y down, z into the head (fusion/wireframe.h): a half
// turn about x of MediaPipe's axes, which keeps the triangles' winding. Its texture coordinates are
// numbered apart from its vertices (one per vertex, permuted); they are put in vertex order first.
// Throws facecap::Error: file_not_found, malformed (naming the line).
blend::Mesh read_canonical_face_mesh(const std::filesystem::path& obj_path);

// ibug68_to_mediapipe468.json's "indices": the vertex of each iBUG point, in iBUG order.
// Throws facecap::Error: file_not_found, malformed.
std::array<int, 68> read_ibug68_indices(const std::filesystem::path& json_path);

}  // namespace facecap::fusion::tools
