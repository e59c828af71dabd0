#include "canonical_face_mesh.h"

#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "facecap/core/error.h"
#include "facecap/core/file_io.h"

namespace facecap::fusion::tools {
namespace {

// blend::parse_obj wants each vertex's texture coordinate at the vertex's own index. The canonical
// mesh gives each vertex exactly one, under another number: rewrite the text so that `vt` line i
// is vertex i's and every corner reads i/i, then parse it with the project's one OBJ reader.
std::string with_uvs_in_vertex_order(const std::string& text, const std::string& source) {
  std::vector<std::string> vt_lines;
  std::map<long, long> vt_of_v;
  std::string out, line;
  std::istringstream in(text);
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.rfind("vt ", 0) == 0) {
      vt_lines.push_back(line);
      continue;
    }
    if (line.rfind("f ", 0) == 0) {
      std::istringstream corners(line.substr(2));
      std::string corner, rewritten = "f";
      while (corners >> corner) {
        long v = 0, vt = 0;
        char slash = 0;
        std::istringstream c(corner);
        if (!(c >> v >> slash >> vt) || slash != '/')
          throw Error(ErrorKind::malformed, source, "line " + std::to_string(line_no) + ": corner '" + corner + "' is not v/vt");
        if (const auto [it, added] = vt_of_v.emplace(v, vt); !added && it->second != vt)
          throw Error(ErrorKind::malformed, source, "vertex " + std::to_string(v) + " has two texture coordinates");
        rewritten += " " + std::to_string(v) + "/" + std::to_string(v);
      }
      out += rewritten + "\n";
      continue;
    }
    out += line + "\n";
  }
  // Every vertex 1..N named by the corners, each with a texture coordinate that exists.
  if (vt_of_v.size() != vt_lines.size() || vt_of_v.empty() || vt_of_v.begin()->first != 1 ||
      vt_of_v.rbegin()->first != static_cast<long>(vt_lines.size()))
    throw Error(ErrorKind::malformed, source, "not every vertex has exactly one texture coordinate");
  for (const auto& [v, vt] : vt_of_v) {
    if (vt < 1 || vt > static_cast<long>(vt_lines.size()))
      throw Error(ErrorKind::malformed, source, "vertex " + std::to_string(v) + " names texture coordinate " + std::to_string(vt) + ", which does not exist");
  }
  for (const auto& [v, vt] : vt_of_v) out += vt_lines[static_cast<std::size_t>(vt - 1)] + "\n";
  return out;
}

}  // namespace

blend::Mesh read_canonical_face_mesh(const std::filesystem::path& obj_path) {
  const std::string source = obj_path.string();
  blend::Mesh mesh = blend::parse_obj(with_uvs_in_vertex_order(read_file(obj_path), source), source);
  // Centimetres to metres, and MediaPipe's y up / z towards the viewer to y down / z into the head.
  mesh.positions.row(0) *= 0.01f;
  mesh.positions.row(1) *= -0.01f;
  mesh.positions.row(2) *= -0.01f;
  blend::compute_normals(mesh.positions, mesh.triangles, &mesh.normals);
  return mesh;
}

std::array<int, 68> read_ibug68_indices(const std::filesystem::path& json_path) {
  const std::string source = json_path.string();
  std::vector<int> indices;
  try {
    indices = nlohmann::json::parse(read_file(json_path)).at("indices").get<std::vector<int>>();
  } catch (const nlohmann::json::exception& e) {
    throw Error(ErrorKind::malformed, source, std::string("no list of 'indices': ") + e.what());
  }
  if (indices.size() != 68) throw Error(ErrorKind::malformed, source, "'indices' must list 68 vertices");
  std::array<int, 68> out{};
  std::copy(indices.begin(), indices.end(), out.begin());
  return out;
}

}  // namespace facecap::fusion::tools
