// facecap_derive_wireframe: derives the standard wireframe (assets/wireframe/, docs/formats.md)
// from MediaPipe's canonical face mesh. Run by scripts/derive-wireframe.sh; the same input gives
// the same bytes, so the committed asset can be checked against its source.
//
//   facecap_derive_wireframe --source DIR --out DIR [--preview DIR]
//
// DIR holds canonical_face_model.obj and ibug68_to_mediapipe468.json.

#include <algorithm>
#include <iostream>
#include <map>
#include <string>

#include <CLI/CLI.hpp>

#include "canonical_face_mesh.h"
#include "facecap/core/error.h"
#include "facecap/fusion/mesh_boundary.h"
#include "facecap/fusion/wireframe.h"
#include "wireframe_opening.h"
#include "wireframe_preview.h"
#include "wireframe_regions.h"

namespace facecap::fusion::tools {
namespace {

namespace fs = std::filesystem;

// Twice: the canonical mesh's edges are 9 mm long on average, the wireframe's 2.3 mm, fine enough
// to carry the range scan's shape of nose, lids and lips (docs/formats.md gives the counts).
constexpr int kSubdivisions = 2;

void open_mouth_and_eyes(blend::Mesh* mesh, const std::string& source) {
  for (const Opening& opening : canonical_openings()) {
    // A ring of n vertices closed over by a fan or strip has n - 2 triangles.
    const int removed = remove_fill(mesh, opening);
    if (removed != static_cast<int>(opening.ring.size()) - 2) {
      throw Error(ErrorKind::malformed, source,
                  "the " + opening.name + " is closed by " + std::to_string(removed) + " triangles, not " +
                      std::to_string(opening.ring.size() - 2) + ": not MediaPipe's canonical topology");
    }
  }
}

// Names each loop by the opening whose first ring vertex it passes; the one left is the outline.
std::map<std::string, std::vector<int>> named_loops(const blend::Mesh& mesh, const std::string& source) {
  std::map<std::string, std::vector<int>> named;
  for (std::vector<int>& loop : boundary_loops(mesh.triangles)) {
    std::string name = "outline";
    for (const Opening& opening : canonical_openings())
      if (std::find(loop.begin(), loop.end(), opening.ring.front()) != loop.end()) name = opening.name;
    if (!named.emplace(name, std::move(loop)).second)
      throw Error(ErrorKind::malformed, source, "has more than one boundary loop of the " + name);
  }
  if (named.size() != 4) throw Error(ErrorKind::malformed, source, "does not have the four boundaries (outline, mouth, eyes)");
  return named;
}

StandardWireframe derive(const fs::path& source_dir) {
  const fs::path obj = source_dir / "canonical_face_model.obj";
  blend::Mesh mesh = read_canonical_face_mesh(obj);
  if (mesh.vertex_count() != StandardWireframe::kOriginalVertexCount)
    throw Error(ErrorKind::malformed, obj.string(), "has " + std::to_string(mesh.vertex_count()) + " vertices, not 468");
  open_mouth_and_eyes(&mesh, obj.string());
  for (int i = 0; i < kSubdivisions; ++i) mesh = blend::subdivided(mesh);
  StandardWireframe w;
  w.mesh = std::move(mesh);
  w.ibug68 = read_ibug68_indices(source_dir / "ibug68_to_mediapipe468.json");
  w.boundary_loops = named_loops(w.mesh, obj.string());
  w.vertex_regions = assign_regions(w.mesh, w.ibug68);
  w.rigid_regions = rigid_regions(w.mesh, w.ibug68, w.vertex_regions);
  return w;
}

void print_summary(const StandardWireframe& w) {
  std::cout << w.vertex_count() << " vertices, " << w.mesh.triangle_count() << " triangles\n";
  for (int r = 0; r < kFaceRegionCount; ++r)
    std::cout << "  region " << to_string(static_cast<FaceRegion>(r)) << ": " << w.vertices_in(static_cast<FaceRegion>(r)).size() << "\n";
  for (const auto& [name, v] : w.rigid_regions) std::cout << "  rigid " << name << ": " << v.size() << "\n";
  for (const auto& [name, v] : w.boundary_loops) std::cout << "  loop " << name << ": " << v.size() << "\n";
}

}  // namespace
}  // namespace facecap::fusion::tools

int main(int argc, char** argv) {
  using namespace facecap;
  std::string source, out, preview;
  CLI::App app{"derive the standard wireframe from MediaPipe's canonical face mesh", "facecap_derive_wireframe"};
  app.add_option("--source", source, "folder with canonical_face_model.obj and ibug68_to_mediapipe468.json")->required();
  app.add_option("--out", out, "folder to write standard_wireframe.obj and standard_wireframe.json into")->required();
  app.add_option("--preview", preview, "folder for pictures of the result (uv_layout.png, front.png, turned.png)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "facecap_derive_wireframe: error: " << e.what() << std::endl;
    return exit_code_for(ErrorKind::usage);
  }
  try {
    const fusion::StandardWireframe w = fusion::tools::derive(source);
    fusion::write_standard_wireframe(w, std::filesystem::path(out) / "standard_wireframe.json", "standard_wireframe.obj",
                                     "MediaPipe canonical_face_model.obj (Apache-2.0; NOTICE), mouth and eyes opened, "
                                     "subdivided twice, metres");
    if (!preview.empty()) fusion::tools::write_wireframe_previews(w, preview);
    fusion::tools::print_summary(w);
    return 0;
  } catch (const Error& e) {
    std::cerr << "facecap_derive_wireframe: error: " << e.what() << std::endl;
    return exit_code_for(e.kind());
  }
}
