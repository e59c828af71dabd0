#pragma once
// The glTF document of a model's basefaces.glb (gltf.h) before it becomes bytes, for writers that
// add to it: lipsync's animated glb (lipsync/animated_gltf.h) is this document plus an animation.
// The document is tinygltf's; a caller includes <tiny_gltf.h> and links TinyGLTF::TinyGLTF itself.

#include <span>
#include <string>

namespace tinygltf {
class Model;
}

namespace facecap::blend {

struct Model;

// Fills `out` (an empty tinygltf model) with what format_basefaces_glb writes (docs/formats.md,
// "basefaces.glb"): node 0 the face, its children the parts, node i showing mesh i, each mesh with
// one morph target per model target in the model's order.
void build_basefaces_gltf(const Model& model, tinygltf::Model* out);

// Appends `values` (count x components floats, packed) to buffer 0 as a buffer view of its own and
// adds an accessor over it: SCALAR, VEC2 or VEC3 for 1, 2 or 3 components; with `with_bounds` the
// per-component min and max that glTF requires of POSITION and of animation inputs. Returns the
// accessor's index. `buffer_target` is the view's target (TINYGLTF_TARGET_ARRAY_BUFFER for vertex
// data, 0 for animation data).
int append_float_accessor(tinygltf::Model* document, std::span<const float> values, int components, bool with_bounds,
                          int buffer_target);

// The document as a glTF binary. Throws facecap::Error (internal, naming `what`) if tinygltf
// cannot serialise it.
std::string serialise_glb(tinygltf::Model& document, const std::string& what);

}  // namespace facecap::blend
