#pragma once
// The virtual rig's ground-truth base-face model: what a perfect fusion of a session of the virtual
// subject would build. The subject has one topology for every expression and draws its albedo in one
// UV layout, so its faces are already "fused": the meshes share vertices and the textures are
// pixel-aligned with the neutral's. Written as the model directory of docs/formats.md through
// blend::write_model_dir, it is what blending is tested and demonstrated on until fusion builds
// models from sessions.
//
// Meshes: the subject's coarse topology (subject.h: coarse_triangles(), ~1.5 mm edges), in the rig
// frame (metres) at the default head pose. Textures: the linear albedo encoded to 8-bit with the
// inverse of the 2.2 power the subject decodes its photograph with. Wrinkles: every true wrinkle
// polyline of the subject, in texture pixels, one region per line (see truth_model.cpp).

#include <cstdint>
#include <filesystem>
#include <string>

#include <opencv2/core.hpp>

#include "facecap/blend/model.h"
#include "facecap/sim/subject.h"

namespace facecap::sim {

struct TruthModelOptions {
  std::filesystem::path asset_dir;    // the subject's files (subject_files()); empty: the shipped assets
  int identity = 0;                   // the subject's identity (identity.h)
  int texture_size = 1024;            // square textures, 64..4096
  bool with_visemes = true;           // the fifteen visemes besides the eleven base faces
  double subject_distance_m = 0.7;    // the default head pose's distance (SimRigOptions's)
  std::uint64_t seed = 1;             // recorded in the model's subject; the ground truth has no random part
  SkinType skin = kScanSkin;          // the subject's skin tone (skin_tone.h)
  bool IsValid(std::string* error) const;
};

// The linear albedo (CV_32FC3) as the 8-bit texture a model stores (CV_8UC3, same channel order).
cv::Mat encode_albedo(const cv::Mat& linear_albedo);

// The model of `subject` (built with options.texture_size). Throws facecap::Error (usage) for
// invalid options or a subject of another texture size.
blend::Model make_truth_model(const Subject& subject, const TruthModelOptions& options);

// Loads the subject from options.asset_dir (subject_files()) and builds its model. Throws facecap::Error
// (file_not_found, malformed from the scan; usage for invalid options).
blend::Model make_truth_model(const TruthModelOptions& options);

}  // namespace facecap::sim
