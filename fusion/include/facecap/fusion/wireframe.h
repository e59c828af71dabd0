#pragma once
// The standard wireframe: the one topology every base-face model of a session shares. Fusion fits
// it to each take's photo and range scan and resamples each take's photo into its UV layout, so
// that meshes correspond vertex by vertex and textures pixel by pixel.
//
// It ships as assets/wireframe/standard_wireframe.{obj,json} (docs/formats.md, "Standard
// wireframe"), derived from MediaPipe's canonical face mesh by facecap_derive_wireframe
// (scripts/derive-wireframe.sh): the mouth and the eyes opened, subdivided twice, in metres.
//
// Frame of the positions: x towards the subject's left, y down, z from the face into the head, so a
// camera in front of the face looking along +z (the photo camera's axes, docs/architecture.md)
// sees it upright and frontal. The origin is MediaPipe's (inside the head, behind the nose).

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "facecap/blend/mesh.h"

namespace facecap::fusion {

// Where a vertex lies on the face. Left and right are the subject's own.
enum class FaceRegion : std::uint8_t {
  forehead,
  brow_left,
  brow_right,
  eye_left,  // the lids
  eye_right,
  nose,
  cheek_left,
  cheek_right,
  mouth,  // the lips
  chin,
  jaw,
};
inline constexpr int kFaceRegionCount = 11;

// Stable lower-case name ("brow_left"), as the asset stores it.
std::string_view to_string(FaceRegion region) noexcept;
std::optional<FaceRegion> face_region_from_string(std::string_view name) noexcept;

struct StandardWireframe {
  static constexpr int kVersion = 1;
  // Vertices 0..467 are MediaPipe's face-mesh landmarks 0..467 at their canonical places; the
  // vertices after them are the subdivision's edge midpoints (blend::subdivided's order).
  static constexpr int kOriginalVertexCount = 468;

  blend::Mesh mesh;                    // metres, the frame above; uvs and unit normals per vertex
  std::array<int, 68> ibug68{};        // the vertex of each iBUG 300-W point, in iBUG order (0 = jaw)
  std::vector<FaceRegion> vertex_regions;  // one per vertex
  // Vertex sets a rigid registration may use: "forehead" and "nose_bridge".
  std::map<std::string, std::vector<int>> rigid_regions;
  // Open boundaries, each a closed chain of vertices in the direction the triangles run their
  // edges: "mouth" (the inner lip margin), "eye_left", "eye_right" (the lid margins) and
  // "outline" (the edge of the face).
  std::map<std::string, std::vector<int>> boundary_loops;

  int vertex_count() const { return mesh.vertex_count(); }
  // The vertices of one region, in index order.
  std::vector<int> vertices_in(FaceRegion region) const;
  // Empty when the parts agree with each other and with the mesh; otherwise what is wrong.
  std::string validate() const;
};

// The shipped wireframe, found through facecap::asset_path ("wireframe/standard_wireframe.json").
// Throws facecap::Error: file_not_found, malformed, unsupported_version (see read_standard_wireframe).
StandardWireframe load_standard_wireframe();

// Reads the JSON description and the OBJ it names (beside it). Throws facecap::Error naming the
// file: file_not_found, unsupported_version (a `format` other than facecap-wireframe or a
// `version` other than 1), malformed (anything that does not parse or fails validate()).
StandardWireframe read_standard_wireframe(const std::filesystem::path& json_path);

// Writes `json_path` and the OBJ `mesh_file` beside it, atomically (the OBJ first). `source`
// describes where the wireframe comes from (a line of the JSON). Throws facecap::Error (io), or
// (internal) for a wireframe that fails validate().
void write_standard_wireframe(const StandardWireframe& wireframe, const std::filesystem::path& json_path,
                              const std::string& mesh_file, const std::string& source);

}  // namespace facecap::fusion
