#pragma once
// Texture normalisation: a take's photo resampled into the standard wireframe's UV layout, so that
// the textures of all takes are pixel-aligned (a texel is the same point of the skin in each).
//
// Per texel of the layout, the point of the take's fitted mesh it stands for is projected through
// the photo camera's full lens model (core/camera_model.h, distortion included) and the photo is
// sampled there bilinearly. A per-take colour correction fitted on rigid skin against the neutral
// (colour_correction.h) brings the take to the neutral's levels. A texel the photo does not see is
// marked with the reason and then filled from the neutral's texture (or, for the neutral itself,
// from the seen texels around it), never sampled stretched. Last, a gutter about the layout's
// islands keeps bilinear lookups at their edges on the skin's colour.
//
// Visibility of a texel, tested in this order (docs/formats.md, "Normalised textures"):
//   back_facing  its triangle faces away from the camera;
//   grazing      the angle between the surface normal (interpolated from the vertex normals) and
//                the ray to the camera exceeds max_view_angle_deg: the photo would be stretched;
//   off_image    its projection is outside the photo (or the lens model cannot project it: behind
//                the camera, or beyond the radius up to which the distortion grows monotonically), or
//                one of the four pixels the bilinear lookup reads shows no mesh at all: the texel
//                lies at the mesh's outline, where the lookup would mix in what is beyond it;
//   occluded     the mesh's own z-buffer, drawn by blend's rasteriser at the photo's size, holds a
//                nearer surface at one of those four pixels, nearer by more than
//                occlusion_tolerance_m plus the depth one and a half pixels span on the surface at
//                its angle (so a slanted surface does not hide itself).

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "facecap/core/camera_model.h"
#include "facecap/core/rig.h"
#include "facecap/fusion/colour_correction.h"
#include "facecap/fusion/wireframe.h"

namespace facecap::fusion {

// What the photo says about one texel (the `state` image of a BakedTexture).
enum class TexelState : std::uint8_t {
  no_surface = 0,  // outside every triangle of the layout (the gutter is drawn there)
  seen = 1,
  back_facing = 2,
  grazing = 3,
  off_image = 4,
  occluded = 5,
};

struct TextureBakeOptions {
  int texture_size = 1024;              // texels on a side
  double max_view_angle_deg = 70;       // grazing limit (above); 70 deg stretches a texel 2.9 times
  double occlusion_tolerance_m = 0.001;  // depth margin of the occlusion test (above)
  int gutter_px = 4;                    // texels about the layout's islands filled from them
  bool colour_correction = true;        // fit and apply the correction when a neutral is given
  std::vector<FaceRegion> correction_regions{FaceRegion::forehead, FaceRegion::nose};
  ColourFitOptions colour_fit;
  bool IsValid(std::string* error) const;
};

struct BakeSummary {
  long surface_texels = 0;  // texels inside the layout
  long seen = 0, back_facing = 0, grazing = 0, off_image = 0, occluded = 0;
  long filled_from_neutral = 0;    // unseen texels copied from the neutral
  long filled_from_surroundings = 0;  // unseen texels filled from seen ones (no neutral given)
  double seconds = 0;
  std::string report() const;
};

struct BakedTexture {
  cv::Mat texture;  // CV_8UC3 (BGR), texture_size x texture_size, pixel (x, y) at uv ((x + 0.5) / N, (y + 0.5) / N)
  cv::Mat state;    // CV_8U, one TexelState per texel
  ColourCorrection colour;  // the correction applied (the identity for the neutral)
  BakeSummary summary;
};

// Bakes takes into one wireframe's layout. The texel-to-triangle raster of the layout is drawn once
// on construction (blend's rasteriser in UV space) and shared by every bake, so one baker serves a
// whole session; bake() is const and may run on several threads at once. The baker copies what it
// needs from `wireframe` and keeps no reference to it.
class TextureBaker {
 public:
  // Throws facecap::Error (usage) for invalid options, (inconsistent) for a wireframe that fails
  // validate().
  explicit TextureBaker(const StandardWireframe& wireframe, const TextureBakeOptions& options = {});

  // `positions`: the take's mesh in wireframe topology (one column per wireframe vertex), in the
  // photo camera's frame (metres). `photo`: CV_8UC3 (BGR) or CV_8UC1 (grey, baked as three equal
  // channels), of the camera's size. `neutral`: the neutral take's bake, whose texture fills the
  // unseen texels and is the colour correction's reference (its `state` may be empty: every
  // texel then counts as seen); nullptr when baking the neutral itself. Throws facecap::Error
  // (inconsistent) for inputs whose sizes or types do not match.
  BakedTexture bake(const Eigen::Matrix3Xf& positions, const cv::Mat& photo, const CameraModel& camera,
                    const BakedTexture* neutral = nullptr) const;

  // The same with the mesh in the rig frame, baked through the rig's "photo" device. Throws
  // facecap::Error (inconsistent) when the rig has no photo camera.
  BakedTexture bake(const Eigen::Matrix3Xf& rig_positions, const cv::Mat& photo, const Rig& rig,
                    const BakedTexture* neutral = nullptr) const;

  const TextureBakeOptions& options() const { return options_; }
  // Per texel the triangle of the layout that holds it (CV_32S, -1 outside) and the region of its
  // nearest corner (CV_8U, 255 outside).
  const cv::Mat& texel_triangles() const { return texel_triangle_; }
  const cv::Mat& texel_regions() const { return texel_region_; }

 private:
  TextureBakeOptions options_;
  int vertex_count_ = 0;
  Eigen::Matrix3Xi triangles_;
  cv::Mat texel_triangle_;  // CV_32S
  cv::Mat texel_bary_;      // CV_32FC3, barycentric coordinates of the texel centre (affine in UV)
  cv::Mat texel_region_;    // CV_8U
};

}  // namespace facecap::fusion
