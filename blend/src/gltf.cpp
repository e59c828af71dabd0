#include "facecap/blend/gltf.h"
#include "facecap/blend/gltf_document.h"

#include <algorithm>
#include <cstring>
#include <sstream>
#include <tiny_gltf.h>

#include <opencv2/imgcodecs.hpp>

#include "facecap/blend/model.h"
#include "facecap/core/error.h"
#include "facecap/core/file_io.h"

namespace facecap::blend {
namespace {

// Blending never needs the pictures a glTF file embeds: skip decoding them.
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

// Copies accessor `index` into a column-major float matrix with `rows` components per element.
// Float data and normalised unsigned bytes/shorts (allowed for TEXCOORD) are accepted.
Eigen::MatrixXf read_accessor(const tinygltf::Model& m, int index, int rows, const std::string& source, const std::string& what) {
  auto fail = [&](const std::string& why) -> Eigen::MatrixXf { throw Error(ErrorKind::malformed, source, what + ": " + why); };
  if (index < 0 || index >= static_cast<int>(m.accessors.size())) return fail("no such accessor");
  const tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(index)];
  const int components = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type));
  if (components != rows) return fail("has " + std::to_string(components) + " components, " + std::to_string(rows) + " expected");
  if (a.sparse.isSparse) return fail("sparse accessors are not supported");
  if (a.bufferView < 0 || a.bufferView >= static_cast<int>(m.bufferViews.size())) return fail("has no buffer view");
  const tinygltf::BufferView& view = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
  if (view.buffer < 0 || view.buffer >= static_cast<int>(m.buffers.size())) return fail("has no buffer");
  const auto& data = m.buffers[static_cast<std::size_t>(view.buffer)].data;
  const int comp_size = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(a.componentType));
  if (comp_size <= 0) return fail("has an unknown component type");
  const std::size_t elem = static_cast<std::size_t>(comp_size * components);
  const std::size_t stride = view.byteStride ? view.byteStride : elem;
  const std::size_t start = view.byteOffset + a.byteOffset;
  if (a.count > 0 && (start + stride * (a.count - 1) + elem > data.size() || start + stride * (a.count - 1) + elem > view.byteOffset + view.byteLength)) {
    return fail("runs past the end of its buffer");
  }
  Eigen::MatrixXf out(rows, static_cast<Eigen::Index>(a.count));
  for (std::size_t i = 0; i < a.count; ++i) {
    const unsigned char* p = data.data() + start + stride * i;
    for (int c = 0; c < rows; ++c) {
      float value = 0;
      switch (a.componentType) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: std::memcpy(&value, p + 4 * c, 4); break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: value = p[c] / 255.0f; break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
          std::uint16_t s;
          std::memcpy(&s, p + 2 * c, 2);
          value = s / 65535.0f;
          break;
        }
        default: return fail("component type must be float (or normalised unsigned for texture coordinates)");
      }
      out(c, static_cast<Eigen::Index>(i)) = value;
    }
  }
  if (!out.allFinite()) return fail("holds non-finite values");
  return out;
}

std::vector<int> read_indices(const tinygltf::Model& m, int index, const std::string& source) {
  if (index < 0 || index >= static_cast<int>(m.accessors.size())) throw Error(ErrorKind::malformed, source, "indices: no such accessor");
  const tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(index)];
  if (a.type != TINYGLTF_TYPE_SCALAR || a.bufferView < 0 || a.bufferView >= static_cast<int>(m.bufferViews.size())) {
    throw Error(ErrorKind::malformed, source, "indices must be a scalar accessor with a buffer view");
  }
  const tinygltf::BufferView& view = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
  if (view.buffer < 0 || view.buffer >= static_cast<int>(m.buffers.size())) throw Error(ErrorKind::malformed, source, "indices: no buffer");
  const auto& data = m.buffers[static_cast<std::size_t>(view.buffer)].data;
  const int size = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(a.componentType));
  if (size != 1 && size != 2 && size != 4) throw Error(ErrorKind::malformed, source, "indices have an unknown type");
  const std::size_t stride = view.byteStride ? view.byteStride : static_cast<std::size_t>(size);
  const std::size_t start = view.byteOffset + a.byteOffset;
  if (a.count > 0 && start + stride * (a.count - 1) + static_cast<std::size_t>(size) > data.size()) {
    throw Error(ErrorKind::malformed, source, "indices run past the end of their buffer");
  }
  std::vector<int> out(a.count);
  for (std::size_t i = 0; i < a.count; ++i) {
    const unsigned char* p = data.data() + start + stride * i;
    std::uint32_t v = 0;
    if (size == 1) v = p[0];
    else if (size == 2) { std::uint16_t s; std::memcpy(&s, p, 2); v = s; }
    else std::memcpy(&v, p, 4);
    if (v > static_cast<std::uint32_t>(std::numeric_limits<int>::max())) throw Error(ErrorKind::malformed, source, "index too large");
    out[i] = static_cast<int>(v);
  }
  return out;
}

// Appends `bytes` to the buffer at a 4-byte boundary and returns the new buffer view's index.
int add_view(tinygltf::Model* m, const void* bytes, std::size_t size, int target) {
  auto& data = m->buffers[0].data;
  while (data.size() % 4) data.push_back(0);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = data.size();
  view.byteLength = size;
  view.target = target;
  const auto* p = static_cast<const unsigned char*>(bytes);
  data.insert(data.end(), p, p + size);
  m->bufferViews.push_back(view);
  return static_cast<int>(m->bufferViews.size()) - 1;
}

int add_vec_accessor(tinygltf::Model* m, const Eigen::MatrixXf& values, bool with_bounds) {
  return append_float_accessor(m, std::span(values.data(), static_cast<std::size_t>(values.size())), static_cast<int>(values.rows()),
                               with_bounds, TINYGLTF_TARGET_ARRAY_BUFFER);
}

}  // namespace

int append_float_accessor(tinygltf::Model* m, std::span<const float> values, int components, bool with_bounds, int buffer_target) {
  if (components < 1 || components > 3 || values.size() % static_cast<std::size_t>(components))
    throw Error(ErrorKind::internal, "glTF accessor", std::to_string(values.size()) + " floats do not make " +
                                                          std::to_string(components) + "-component elements");
  tinygltf::Accessor a;
  a.bufferView = add_view(m, values.data(), sizeof(float) * values.size(), buffer_target);
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.count = values.size() / static_cast<std::size_t>(components);
  a.type = components == 1 ? TINYGLTF_TYPE_SCALAR : components == 2 ? TINYGLTF_TYPE_VEC2 : TINYGLTF_TYPE_VEC3;
  if (with_bounds) {
    for (int c = 0; c < components; ++c) {
      double lo = 0, hi = 0;
      for (std::size_t i = static_cast<std::size_t>(c); i < values.size(); i += static_cast<std::size_t>(components)) {
        const bool first = i < static_cast<std::size_t>(components);
        lo = first ? values[i] : std::min<double>(lo, values[i]);
        hi = first ? values[i] : std::max<double>(hi, values[i]);
      }
      a.minValues.push_back(lo);
      a.maxValues.push_back(hi);
    }
  }
  m->accessors.push_back(a);
  return static_cast<int>(m->accessors.size()) - 1;
}

GltfMesh read_glb_mesh(const std::filesystem::path& path) {
  const std::string bytes = read_file(path);
  const std::string source = path.string();
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&skip_image, nullptr);
  tinygltf::Model m;
  std::string err, warn;
  if (!loader.LoadBinaryFromMemory(&m, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                   static_cast<unsigned int>(bytes.size()), path.parent_path().string())) {
    throw Error(ErrorKind::malformed, source, "not a readable glTF binary: " + (err.empty() ? std::string("unknown error") : err));
  }
  if (m.meshes.empty() || m.meshes[0].primitives.empty()) throw Error(ErrorKind::malformed, source, "holds no mesh");
  const tinygltf::Mesh& mesh = m.meshes[0];
  const tinygltf::Primitive& prim = mesh.primitives[0];
  if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) throw Error(ErrorKind::malformed, source, "first primitive is not triangles");
  auto attr = [&](const char* name) {
    const auto it = prim.attributes.find(name);
    return it == prim.attributes.end() ? -1 : it->second;
  };
  if (attr("POSITION") < 0 || attr("TEXCOORD_0") < 0) throw Error(ErrorKind::malformed, source, "mesh needs POSITION and TEXCOORD_0");
  GltfMesh out;
  out.mesh.positions = read_accessor(m, attr("POSITION"), 3, source, "POSITION");
  out.mesh.uvs = read_accessor(m, attr("TEXCOORD_0"), 2, source, "TEXCOORD_0");
  if (attr("NORMAL") >= 0) out.mesh.normals = read_accessor(m, attr("NORMAL"), 3, source, "NORMAL");
  if (prim.indices < 0) throw Error(ErrorKind::malformed, source, "mesh has no indices");
  const std::vector<int> idx = read_indices(m, prim.indices, source);
  if (idx.size() % 3) throw Error(ErrorKind::malformed, source, "index count is not a multiple of three");
  out.mesh.triangles = Eigen::Map<const Eigen::Matrix3Xi>(idx.data(), 3, static_cast<Eigen::Index>(idx.size() / 3));
  if (const std::string why = out.mesh.validate(); !why.empty()) throw Error(ErrorKind::malformed, source, "mesh " + why);
  for (std::size_t t = 0; t < prim.targets.size(); ++t) {
    const auto it = prim.targets[t].find("POSITION");
    if (it == prim.targets[t].end()) throw Error(ErrorKind::malformed, source, "morph target " + std::to_string(t) + " has no POSITION");
    Eigen::Matrix3Xf delta = read_accessor(m, it->second, 3, source, "morph target " + std::to_string(t));
    if (delta.cols() != out.mesh.positions.cols()) throw Error(ErrorKind::malformed, source, "morph target " + std::to_string(t) + " has the wrong vertex count");
    out.target_deltas.push_back(std::move(delta));
  }
  if (mesh.extras.IsObject() && mesh.extras.Has("targetNames")) {
    const tinygltf::Value& names = mesh.extras.Get("targetNames");
    if (names.IsArray()) {
      for (std::size_t i = 0; i < names.ArrayLen(); ++i) {
        if (!names.Get(static_cast<int>(i)).IsString()) throw Error(ErrorKind::malformed, source, "targetNames holds a non-string");
        out.target_names.push_back(names.Get(static_cast<int>(i)).Get<std::string>());
      }
    }
  }
  for (double w : mesh.weights) out.default_weights.push_back(static_cast<float>(w));
  for (const tinygltf::Mesh& each : m.meshes) out.mesh_names.push_back(each.name);
  return out;
}

namespace {

int add_index_accessor(tinygltf::Model* m, const Eigen::Matrix3Xi& triangles) {
  const Eigen::Matrix<std::uint32_t, 3, Eigen::Dynamic> idx = triangles.cast<std::uint32_t>();
  tinygltf::Accessor a;
  a.bufferView = add_view(m, idx.data(), sizeof(std::uint32_t) * static_cast<std::size_t>(idx.size()), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  a.count = static_cast<std::size_t>(idx.size());
  a.type = TINYGLTF_TYPE_SCALAR;
  m->accessors.push_back(a);
  return static_cast<int>(m->accessors.size()) - 1;
}

// Embeds `texture` as PNG and adds a material that shows it; returns the material's index. The
// parts are seen from inside (the mouth's cavity) as well as outside: they are double-sided.
int add_textured_material(tinygltf::Model* m, const cv::Mat& texture, const std::string& name, bool double_sided) {
  std::vector<unsigned char> png;
  cv::imencode(".png", texture, png);  // OpenCV writes its BGR memory as RGB PNG
  tinygltf::Image image;
  image.name = name;
  image.mimeType = "image/png";
  image.bufferView = add_view(m, png.data(), png.size(), 0);
  m->bufferViews.back().target = 0;
  m->images.push_back(image);
  if (m->samplers.empty()) {
    tinygltf::Sampler sampler;
    sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
    sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
    sampler.wrapS = sampler.wrapT = TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
    m->samplers.push_back(sampler);
  }
  tinygltf::Texture gltf_texture;
  gltf_texture.source = static_cast<int>(m->images.size()) - 1;
  gltf_texture.sampler = 0;
  m->textures.push_back(gltf_texture);
  tinygltf::Material material;
  material.name = name;
  material.pbrMetallicRoughness.baseColorTexture.index = static_cast<int>(m->textures.size()) - 1;
  material.pbrMetallicRoughness.metallicFactor = 0.0;
  material.pbrMetallicRoughness.roughnessFactor = 0.8;
  material.doubleSided = double_sided;
  m->materials.push_back(material);
  return static_cast<int>(m->materials.size()) - 1;
}

// One mesh whose base is `base` (normals included) with one morph target per entry of `targets`
// (POSITION and NORMAL displacements), named by `target_names`, all weights 0.
tinygltf::Mesh morph_mesh(tinygltf::Model* m, const std::string& name, const Mesh& base, const std::vector<const Eigen::Matrix3Xf*>& targets,
                          const std::vector<std::string>& target_names, int material) {
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.indices = add_index_accessor(m, base.triangles);
  prim.attributes["POSITION"] = add_vec_accessor(m, base.positions, true);
  prim.attributes["NORMAL"] = add_vec_accessor(m, base.normals, false);
  prim.attributes["TEXCOORD_0"] = add_vec_accessor(m, base.uvs, false);
  prim.material = material;
  tinygltf::Mesh mesh;
  mesh.name = name;
  tinygltf::Value::Array names;
  Eigen::Matrix3Xf normals;
  for (std::size_t i = 0; i < targets.size(); ++i) {
    compute_normals(*targets[i], base.triangles, &normals);
    std::map<std::string, int> target;
    target["POSITION"] = add_vec_accessor(m, *targets[i] - base.positions, true);
    target["NORMAL"] = add_vec_accessor(m, normals - base.normals, false);
    prim.targets.push_back(target);
    names.emplace_back(target_names[i]);
    mesh.weights.push_back(0.0);
  }
  mesh.primitives.push_back(prim);
  tinygltf::Value::Object extras;
  extras["targetNames"] = tinygltf::Value(std::move(names));
  mesh.extras = tinygltf::Value(std::move(extras));
  return mesh;
}

}  // namespace

void build_basefaces_gltf(const Model& model, tinygltf::Model* out) {
  tinygltf::Model& m = *out;
  m.asset.version = "2.0";
  m.asset.generator = "facecap";
  m.buffers.resize(1);

  std::vector<std::string> target_names;
  std::vector<const Eigen::Matrix3Xf*> face_targets;
  for (const Face& face : model.targets) {
    target_names.push_back(face.name);
    face_targets.push_back(&face.positions);
  }
  const int skin = model.neutral.texture.empty() ? -1 : add_textured_material(&m, model.neutral.texture, "skin", false);
  const std::string name = model.subject.empty() ? "basefaces" : model.subject;
  m.meshes.push_back(morph_mesh(&m, name, model.neutral_mesh(), face_targets, target_names, skin));

  tinygltf::Node node;
  node.mesh = 0;
  node.name = name;
  // Vertex data stay in the rig frame (y down, z away from the camera); glTF viewers are y-up
  // with the viewer on +z, so the node turns the head half a turn about x to stand upright.
  node.rotation = {1.0, 0.0, 0.0, 0.0};
  m.nodes.push_back(node);
  // Each part on a child node without a transform of its own: it turns with the head.
  for (const Part& part : model.parts) {
    Mesh base = part.mesh;
    compute_normals(base.positions, base.triangles, &base.normals);
    std::vector<const Eigen::Matrix3Xf*> placements;
    for (const Eigen::Matrix3Xf& p : part.target_positions) placements.push_back(&p);
    const int material = add_textured_material(&m, part.texture, part.name, true);
    m.meshes.push_back(morph_mesh(&m, part.name, base, placements, target_names, material));
    tinygltf::Node child;
    child.mesh = static_cast<int>(m.meshes.size()) - 1;
    child.name = part.name;
    m.nodes.push_back(child);
    m.nodes[0].children.push_back(static_cast<int>(m.nodes.size()) - 1);
  }
  tinygltf::Scene scene;
  scene.nodes.push_back(0);
  m.scenes.push_back(scene);
  m.defaultScene = 0;
}

std::string serialise_glb(tinygltf::Model& document, const std::string& what) {
  tinygltf::TinyGLTF writer;
  std::ostringstream out;
  if (!writer.WriteGltfSceneToStream(&document, out, false, true)) throw Error(ErrorKind::internal, what, "tinygltf could not serialise the model");
  return out.str();
}

std::string format_basefaces_glb(const Model& model) {
  tinygltf::Model m;
  build_basefaces_gltf(model, &m);
  return serialise_glb(m, "basefaces.glb");
}

}  // namespace facecap::blend
