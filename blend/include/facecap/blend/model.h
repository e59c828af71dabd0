#pragma once
// The base-face model: the neutral face and its targets (the eleven base faces and the visemes),
// every one a whole mesh of one shared topology (rig frame, metres) with a texture normalised to
// the neutral's layout (one size, pixel-aligned), plus the wrinkle regions and, optionally, parts
// beside the face (eyeballs, the mouth interior: part.h). On disk it is the model directory laid
// out in docs/formats.md ("Model directory").
//
// Fusion writes models with write_model_dir, the simulator writes its ground-truth models the
// same way, and blending reads them with read_model_dir, which refuses an inconsistent model.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "facecap/blend/expressions.h"
#include "facecap/blend/mesh.h"
#include "facecap/blend/part.h"
#include "facecap/blend/wrinkles.h"

namespace facecap::blend {

// One take of the model: the neutral or a target.
struct Face {
  std::string name;       // canonical name (expressions.h) or a lab's own name
  TargetKind kind = TargetKind::base;
  std::string facs;       // "AU9"; empty for visemes
  std::string arkit;      // nearest ARKit blend shape(s), "+"-joined; may be empty
  Eigen::Matrix3Xf positions;  // same vertex count and order as the neutral's
  cv::Mat texture;        // CV_8UC3 (BGR in memory, RGB in the PNG), the neutral's size
};

// Which vertices of the topology are a landmark scheme's points, in the scheme's order: for
// "ibug68" the 68 iBUG 300-W points (fusion's standard wireframe keeps them as vertices).
struct ModelLandmarks {
  std::string scheme;
  std::vector<int> vertices;
};

struct Model {
  static constexpr int kVersion = 1;
  Face neutral;                  // kind neutral
  Mesh topology;                 // the shared uvs and triangles (positions/normals: the neutral's)
  std::vector<Face> targets;     // base faces and visemes, in the manifest's order
  WrinkleSet wrinkles;           // may have no regions
  std::string subject;           // free text (a subject id); may be empty
  std::vector<Part> parts;       // eyeballs, mouth interior; may be empty
  std::optional<ModelLandmarks> landmarks;  // absent for a mesh without named landmark vertices
  // Where the model came from (the session, the rig, the program and its options), as the builder
  // records it: a JSON object written as model.json's "provenance"; empty for none.
  nlohmann::json provenance = nlohmann::json::object();

  // Index into `targets`, or -1.
  int find(std::string_view name) const;
  // The neutral's mesh with normals recomputed.
  Mesh neutral_mesh() const;

  // Empty when consistent; otherwise the first problem, naming the target ("texture of
  // 'brow_raise' is 512x512, the neutral's is 1024x1024").
  std::string validate() const;
};

// A Face filled from the canonical table when `name` is canonical (kind, facs, arkit).
Face make_face(const std::string& name, Eigen::Matrix3Xf positions, cv::Mat texture);

// Reads and validates a model directory. Throws facecap::Error: file_not_found (no model.json,
// a missing mesh or texture), malformed, unsupported_version (format or version), inconsistent
// (topologies, vertex counts, texture sizes, wrinkle targets that are not in the model, parts
// whose placements disagree with their mesh or the targets).
Model read_model_dir(const std::filesystem::path& dir);

// Writes a whole model directory: model.json, meshes/, textures/, wrinkles.json, parts/ (when
// the model has parts) and basefaces.glb. Every file is written atomically, model.json last, so a reader never sees a
// manifest whose files are not all there. Validates first: throws facecap::Error (inconsistent)
// for a model read_model_dir would refuse, io when a file cannot be written.
void write_model_dir(const Model& model, const std::filesystem::path& dir);

}  // namespace facecap::blend
