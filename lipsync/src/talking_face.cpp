#include "facecap/lipsync/talking_face.h"

#include <algorithm>

#include "facecap/blend/model.h"
#include "facecap/blend/sheet.h"
#include "facecap/core/error.h"

namespace facecap::lipsync {
namespace {

constexpr float kMovingVertex_m = 0.001;  // a vertex some target moves by more than this is the face's
constexpr float kFramingMargin = 1.25f;    // the framed region grown about its centre: room around the face

// What the camera frames: the vertices the targets move (the face from brows to chin, without the
// scalp, neck and shoulders a scan carries), grown by the margin; the whole neutral when no
// target moves anything.
blend::Mesh framed_region(const blend::Model& model) {
  const blend::Mesh neutral = model.neutral_mesh();
  std::vector<int> moving;
  for (int v = 0; v < neutral.vertex_count(); ++v) {
    for (const blend::Face& target : model.targets) {
      if ((target.positions.col(v) - neutral.positions.col(v)).norm() > kMovingVertex_m) {
        moving.push_back(v);
        break;
      }
    }
  }
  if (moving.empty()) return neutral;
  blend::Mesh region;
  region.positions.resize(3, static_cast<Eigen::Index>(moving.size()));
  for (std::size_t i = 0; i < moving.size(); ++i) region.positions.col(static_cast<Eigen::Index>(i)) = neutral.positions.col(moving[i]);
  const Eigen::Vector3f centre = 0.5f * (region.positions.rowwise().minCoeff() + region.positions.rowwise().maxCoeff());
  region.positions = (kFramingMargin * (region.positions.colwise() - centre)).colwise() + centre;
  return region;
}

}  // namespace

bool FaceFrameOptions::IsValid(std::string* error) const {
  std::string why;
  if (width < 16 || width > 4096 || height < 16 || height > 4096) why = "the frame must be 16 to 4096 pixels on each side";
  else render.IsValid(&why);
  if (error) *error = why;
  return why.empty();
}

TalkingFaceRenderer::TalkingFaceRenderer(const blend::Model& model, const FaceFrameOptions& options)
    : model_(model), options_(options), geometry_(model) {
  if (std::string why; !options.IsValid(&why)) throw Error(ErrorKind::usage, "talking face", why);
  viewpoint_.camera = blend::render::framing_camera(framed_region(model), options.width, options.height, &viewpoint_.camera_from_model);
  parts_.resize(static_cast<std::size_t>(geometry_.part_count()));
}

cv::Mat TalkingFaceRenderer::render(std::span<const float> weights) {
  geometry_.blend(weights, &face_);
  for (int p = 0; p < geometry_.part_count(); ++p) geometry_.blend_part(p, weights, &parts_[static_cast<std::size_t>(p)]);
  // Texture blending costs more than the geometry at model texture sizes; a pause in speech
  // repeats the same weights frame after frame.
  if (texture_.empty() || !std::equal(weights.begin(), weights.end(), texture_weights_.begin(), texture_weights_.end())) {
    blend::TextureBlendOptions texture_options;
    texture_options.method = options_.texture;
    blend::blend_texture(model_, weights, texture_options, &texture_);
    texture_weights_.assign(weights.begin(), weights.end());
  }
  const auto scene = blend::with_parts(face_, texture_, parts_, model_);
  return blend::render::render_meshes(scene, viewpoint_.camera, viewpoint_.camera_from_model, options_.render, nullptr, &buffers_);
}

}  // namespace facecap::lipsync
