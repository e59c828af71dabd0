#include "facecap/sim/mesh.h"

#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <cstring>
#include <map>

#include "facecap/core/error.h"
#include "facecap/core/file_io.h"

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

namespace {

// Reads accessor `index` as `components` floats per element (or integers widened to int).
template <typename T>
std::vector<T> read_accessor(const tinygltf::Model& model, int index, int components, const std::string& source) {
  if (index < 0 || index >= static_cast<int>(model.accessors.size()))
    throw Error(ErrorKind::malformed, source, "accessor " + std::to_string(index) + " is missing");
  const auto& acc = model.accessors[index];
  if (acc.bufferView < 0 || acc.bufferView >= static_cast<int>(model.bufferViews.size()))
    throw Error(ErrorKind::malformed, source, "accessor without a buffer view");
  const auto& view = model.bufferViews[acc.bufferView];
  if (view.buffer < 0 || view.buffer >= static_cast<int>(model.buffers.size()))
    throw Error(ErrorKind::malformed, source, "buffer view without a buffer");
  const auto& buffer = model.buffers[view.buffer].data;
  const int component_bytes = tinygltf::GetComponentSizeInBytes(acc.componentType);
  const int count_per = tinygltf::GetNumComponentsInType(acc.type);
  if (component_bytes <= 0 || count_per != components)
    throw Error(ErrorKind::malformed, source, "accessor " + std::to_string(index) + " has an unexpected type");
  const std::size_t stride = view.byteStride ? view.byteStride : static_cast<std::size_t>(component_bytes * count_per);
  const std::size_t start = view.byteOffset + acc.byteOffset;
  if (acc.count == 0 || start + stride * (acc.count - 1) + component_bytes * count_per > buffer.size())
    throw Error(ErrorKind::malformed, source, "accessor " + std::to_string(index) + " runs past its buffer");
  std::vector<T> out(acc.count * components);
  for (std::size_t i = 0; i < acc.count; ++i) {
    const unsigned char* p = buffer.data() + start + stride * i;
    for (int c = 0; c < components; ++c) {
      const unsigned char* q = p + c * component_bytes;
      switch (acc.componentType) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: { float f; std::memcpy(&f, q, 4); out[i * components + c] = static_cast<T>(f); break; }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { std::uint16_t s; std::memcpy(&s, q, 2); out[i * components + c] = static_cast<T>(s); break; }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { std::uint32_t s; std::memcpy(&s, q, 4); out[i * components + c] = static_cast<T>(s); break; }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: out[i * components + c] = static_cast<T>(*q); break;
        default: throw Error(ErrorKind::malformed, source, "unsupported accessor component type");
      }
    }
  }
  return out;
}

}  // namespace

TriMesh load_glb_mesh(const std::filesystem::path& path) {
  const std::string bytes = read_file(path);
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  const bool ok = loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                              static_cast<unsigned int>(bytes.size()), path.parent_path().string());
  if (!ok) throw Error(ErrorKind::malformed, path.string(), "not a readable glTF binary: " + err);
  if (model.meshes.empty() || model.meshes[0].primitives.empty())
    throw Error(ErrorKind::malformed, path.string(), "holds no mesh");
  const auto& prim = model.meshes[0].primitives[0];
  if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1)
    throw Error(ErrorKind::malformed, path.string(), "first primitive is not a triangle list");
  const auto pos_it = prim.attributes.find("POSITION");
  const auto uv_it = prim.attributes.find("TEXCOORD_0");
  if (pos_it == prim.attributes.end() || uv_it == prim.attributes.end() || prim.indices < 0)
    throw Error(ErrorKind::malformed, path.string(), "mesh needs POSITION, TEXCOORD_0 and indices");
  const auto pos = read_accessor<float>(model, pos_it->second, 3, path.string());
  const auto uv = read_accessor<float>(model, uv_it->second, 2, path.string());
  const auto idx = read_accessor<int>(model, prim.indices, 1, path.string());
  const std::size_t n = pos.size() / 3;
  if (uv.size() / 2 != n || idx.size() % 3 != 0)
    throw Error(ErrorKind::malformed, path.string(), "attribute counts disagree");
  TriMesh mesh;
  for (std::size_t i = 0; i < n; ++i) {
    mesh.positions.emplace_back(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]);
    mesh.uvs.emplace_back(uv[2 * i], uv[2 * i + 1]);
  }
  for (std::size_t i = 0; i < idx.size(); i += 3) {
    for (int k = 0; k < 3; ++k)
      if (idx[i + k] < 0 || static_cast<std::size_t>(idx[i + k]) >= n)
        throw Error(ErrorKind::malformed, path.string(), "triangle index out of range");
    mesh.triangles.emplace_back(idx[i], idx[i + 1], idx[i + 2]);
  }
  mesh.compute_normals();
  return mesh;
}

}  // namespace facecap::sim
