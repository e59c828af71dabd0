#include "facecap/fusion/wireframe.h"

#include <algorithm>
#include <set>

#include <nlohmann/json.hpp>

#include "facecap/core/assets.h"
#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "facecap/fusion/mesh_boundary.h"

namespace facecap::fusion {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr std::array<std::string_view, kFaceRegionCount> kRegionNames = {
    "forehead", "brow_left", "brow_right", "eye_left", "eye_right", "nose",
    "cheek_left", "cheek_right", "mouth", "chin", "jaw"};

const std::array<std::string_view, 2> kRigidRegionNames = {"forehead", "nose_bridge"};
const std::array<std::string_view, 4> kLoopNames = {"eye_left", "eye_right", "mouth", "outline"};

std::string check_index_set(const std::string& what, const std::vector<int>& indices, int limit) {
  if (indices.empty()) return what + " is empty";
  std::set<int> seen;
  for (int i : indices) {
    if (i < 0 || i >= limit) return what + " has vertex " + std::to_string(i) + ", out of range 0.." + std::to_string(limit - 1);
    if (!seen.insert(i).second) return what + " lists vertex " + std::to_string(i) + " twice";
  }
  return {};
}

template <std::size_t N>
std::string check_names(const std::string& what, const std::map<std::string, std::vector<int>>& sets,
                        const std::array<std::string_view, N>& names) {
  if (sets.size() != N) return what + " must be exactly the " + std::to_string(N) + " documented ones";
  for (std::string_view name : names)
    if (!sets.count(std::string(name))) return what + " has no '" + std::string(name) + "'";
  return {};
}

// True when `loop` runs the same cycle as one of `boundaries` (from boundary_loops, each starting
// at its smallest vertex), from whichever vertex it starts.
bool is_one_of(const std::vector<int>& loop, const std::vector<std::vector<int>>& boundaries) {
  if (loop.empty()) return false;
  const auto smallest = std::min_element(loop.begin(), loop.end());
  std::vector<int> rotated(smallest, loop.end());
  rotated.insert(rotated.end(), loop.begin(), smallest);
  return std::find(boundaries.begin(), boundaries.end(), rotated) != boundaries.end();
}

std::string check_loops(const StandardWireframe& w) {
  if (std::string why = check_names("boundary_loops", w.boundary_loops, kLoopNames); !why.empty()) return why;
  const std::vector<std::vector<int>> boundaries = boundary_loops(w.mesh.triangles);
  for (const auto& [name, loop] : w.boundary_loops) {
    if (std::string why = check_index_set("boundary loop '" + name + "'", loop, w.vertex_count()); !why.empty()) return why;
    if (!is_one_of(loop, boundaries)) return "boundary loop '" + name + "' is not an open boundary of the mesh";
  }
  return {};
}

template <typename T>
T get_field(const json& j, const char* key, const std::string& source) {
  if (!j.contains(key)) throw Error(ErrorKind::malformed, source, std::string("has no '") + key + "'");
  try {
    return j.at(key).get<T>();
  } catch (const json::exception&) {
    throw Error(ErrorKind::malformed, source, std::string("'") + key + "' has the wrong type");
  }
}

json parse_manifest(const fs::path& json_path) {
  const std::string source = json_path.string();
  json j;
  try {
    j = json::parse(read_file(json_path, 64 << 20));
  } catch (const json::exception& e) {
    throw Error(ErrorKind::malformed, source, std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object() || !j.contains("format") || j["format"] != "facecap-wireframe")
    throw Error(ErrorKind::unsupported_version, source, "format must be 'facecap-wireframe'");
  if (!j.contains("version") || j["version"] != StandardWireframe::kVersion) {
    throw Error(ErrorKind::unsupported_version, source,
                "version " + (j.contains("version") ? j["version"].dump() : std::string("(missing)")) +
                    " is not one this build reads (1)");
  }
  return j;
}

std::vector<FaceRegion> parse_regions(const json& j, const std::string& source) {
  const auto names = get_field<std::vector<std::string>>(j, "regions", source);
  if (names.size() != kRegionNames.size() || !std::equal(names.begin(), names.end(), kRegionNames.begin()))
    throw Error(ErrorKind::malformed, source, "'regions' must list the documented regions in their order");
  std::vector<FaceRegion> regions;
  for (int index : get_field<std::vector<int>>(j, "vertex_regions", source)) {
    if (index < 0 || index >= kFaceRegionCount)
      throw Error(ErrorKind::malformed, source, "'vertex_regions' has region " + std::to_string(index) + ", out of range");
    regions.push_back(static_cast<FaceRegion>(index));
  }
  return regions;
}

}  // namespace

std::string_view to_string(FaceRegion region) noexcept { return kRegionNames[static_cast<std::size_t>(region)]; }

std::optional<FaceRegion> face_region_from_string(std::string_view name) noexcept {
  for (std::size_t i = 0; i < kRegionNames.size(); ++i)
    if (kRegionNames[i] == name) return static_cast<FaceRegion>(i);
  return std::nullopt;
}

std::vector<int> StandardWireframe::vertices_in(FaceRegion region) const {
  std::vector<int> out;
  for (std::size_t v = 0; v < vertex_regions.size(); ++v)
    if (vertex_regions[v] == region) out.push_back(static_cast<int>(v));
  return out;
}

std::string StandardWireframe::validate() const {
  if (std::string why = mesh.validate(); !why.empty()) return "mesh " + why;
  const int n = vertex_count();
  if (n < kOriginalVertexCount) return "has fewer than the 468 original vertices";
  if (mesh.normals.cols() != n) return "mesh has no normals";
  if (std::string why = check_index_set("ibug68", {ibug68.begin(), ibug68.end()}, kOriginalVertexCount); !why.empty()) return why;
  if (static_cast<int>(vertex_regions.size()) != n)
    return "has " + std::to_string(vertex_regions.size()) + " vertex regions for " + std::to_string(n) + " vertices";
  if (std::string why = check_names("rigid_regions", rigid_regions, kRigidRegionNames); !why.empty()) return why;
  for (const auto& [name, vertices] : rigid_regions)
    if (std::string why = check_index_set("rigid region '" + name + "'", vertices, n); !why.empty()) return why;
  return check_loops(*this);
}

StandardWireframe load_standard_wireframe() {
  return read_standard_wireframe(asset_path("wireframe/standard_wireframe.json"));
}

StandardWireframe read_standard_wireframe(const fs::path& json_path) {
  const std::string source = json_path.string();
  const json j = parse_manifest(json_path);
  const auto mesh_file = get_field<std::string>(j, "mesh", source);
  if (mesh_file.empty() || fs::path(mesh_file).filename() != fs::path(mesh_file))
    throw Error(ErrorKind::malformed, source, "'mesh' must name a file beside it");
  StandardWireframe w;
  w.mesh = blend::read_obj(json_path.parent_path() / mesh_file);
  const auto ibug = get_field<std::vector<int>>(j, "ibug68", source);
  if (ibug.size() != w.ibug68.size()) throw Error(ErrorKind::malformed, source, "'ibug68' must list 68 vertices");
  std::copy(ibug.begin(), ibug.end(), w.ibug68.begin());
  w.vertex_regions = parse_regions(j, source);
  w.rigid_regions = get_field<std::map<std::string, std::vector<int>>>(j, "rigid_regions", source);
  w.boundary_loops = get_field<std::map<std::string, std::vector<int>>>(j, "boundary_loops", source);
  std::string why;
  try {
    why = w.validate();
  } catch (const Error& e) {  // a mesh whose boundary is not a manifold's
    why = e.problem();
  }
  if (!why.empty()) throw Error(ErrorKind::malformed, source, why);
  return w;
}

void write_standard_wireframe(const StandardWireframe& wireframe, const fs::path& json_path, const std::string& mesh_file,
                              const std::string& source) {
  if (const std::string why = wireframe.validate(); !why.empty()) throw Error(ErrorKind::internal, "standard wireframe", why);
  json j;
  j["format"] = "facecap-wireframe";
  j["version"] = StandardWireframe::kVersion;
  j["source"] = source;
  j["mesh"] = mesh_file;
  j["units"] = "metres; x the subject's left, y down, z into the head (docs/formats.md)";
  j["vertex_count"] = wireframe.vertex_count();
  j["triangle_count"] = wireframe.mesh.triangle_count();
  j["original_vertex_count"] = StandardWireframe::kOriginalVertexCount;
  j["ibug68"] = wireframe.ibug68;
  j["originals"] = "vertices 0..467 are MediaPipe face-mesh landmarks 0..467; the rest are edge midpoints";
  j["regions"] = std::vector<std::string>(kRegionNames.begin(), kRegionNames.end());
  std::vector<int> regions;
  for (FaceRegion r : wireframe.vertex_regions) regions.push_back(static_cast<int>(r));
  j["vertex_regions"] = regions;
  j["rigid_regions"] = wireframe.rigid_regions;
  j["boundary_loops"] = wireframe.boundary_loops;
  blend::write_obj(wireframe.mesh, json_path.parent_path() / mesh_file);
  write_file_atomic(json_path, j.dump(1) + "\n");
}

}  // namespace facecap::fusion
