#pragma once
// The pictures an operator checks after a build (facecap build --debug DIR; docs/formats.md, "Build
// debug pictures"): per take the fitted wireframe and the landmarks over the photo, and the depth map
// registered to the photo; for the session the normalised textures side by side. Pictures only: no
// figure is computed here that the build does not already report.
//
// Every function returns a new 8-bit BGR image and keeps nothing. Inputs that do not fit together
// (an empty image, 67 landmarks, vectors of different lengths, sizes or types that disagree) throw
// facecap::Error (inconsistent) naming the picture; a tile size out of range throws (usage).

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "facecap/blend/mesh.h"
#include "facecap/core/camera_model.h"

namespace facecap::fusion {

// The wireframe's colours (BGR) and opacities over the photo: interior edges faint, so that the skin
// stays visible through a dense mesh, the open boundaries (outline, eyes, mouth) stronger, since
// they show best whether the fit follows the face.
inline const cv::Scalar kWireframeEdgeColour(255, 255, 255), kWireframeBoundaryColour(255, 220, 0);
inline constexpr double kWireframeEdgeOpacity = 0.3, kWireframeBoundaryOpacity = 0.8;

// The photo (8/16-bit, grey/BGR/BGRA; shown as 8-bit BGR) with the fitted wireframe's edges drawn
// thin and translucent, projected through `camera`'s full lens model (vertices behind the camera or
// beyond the radius where the lens model folds back are left out, with their triangles), edges of
// back-facing triangles left out, and the 68 landmarks over it (landmark_drawing.h: detector points
// green, operator points (from_operator[i]) orange, each a small cross, the iBUG contours joined).
// `mesh` may be empty (positions 0 columns): then only the landmarks, and `camera` is not used;
// otherwise the camera must be valid and of the photo's size. Returns CV_8UC3 of the photo's size.
cv::Mat draw_fit_over_photo(const cv::Mat& photo, const std::vector<cv::Point2d>& landmarks,
                            const std::vector<bool>& from_operator, const blend::Mesh& mesh, const CameraModel& camera);

// The depth range a depth picture's colours span: robust percentiles of the finite depths, so that
// a few stray points (the background, a flyer) do not flatten the face into one colour, and at
// most 10 cm deep (a face from the nose tip to the ears), so that the neck and shoulders do not.
struct DepthRange {
  double near_m = 0, far_m = 0;
  bool empty() const { return !(far_m > near_m); }
};
// From the 2nd percentile of the finite depths to the 98th, or 10 cm beyond the 2nd when that is
// nearer; widened to at least 1 mm; empty when no depth is finite.
DepthRange robust_depth_range(const cv::Mat& depth);

// The registered depth map (CV_32F metres, NaN = none) as a picture: COLORMAP_TURBO over
// robust_depth_range (near red, far blue, beyond the range clamped), NaN black, pixels in `filled`
// (CV_8U of the map's size, 255 = filled hole; may be empty) hatched with white diagonal stripes so
// an operator sees what was filled, and in the bottom-left corner a colour scale labelled with the
// range's ends in millimetres. Returns CV_8UC3 of the map's size.
cv::Mat draw_registered_depth(const cv::Mat& depth, const cv::Mat& filled);

// Where draw_textures_side_by_side puts texture i: tiles in rows of `columns` (the smallest count
// whose square holds them all), each under a band holding its name.
struct TextureSheetLayout {
  int count = 0, tile_px = 0, columns = 0, rows = 0;
  static constexpr int kMarginPx = 4;  // between tiles and about the sheet
  int label_px() const;                // the name band's height
  cv::Rect tile(int index) const;
  cv::Rect label(int index) const;
  cv::Size size() const;
};
TextureSheetLayout texture_sheet_layout(int count, int tile_px);

// The colour (BGR) and opacity of texels the photo did not see.
inline const cv::Scalar kUnseenTexelTint(255, 0, 255);
inline constexpr double kUnseenTexelOpacity = 0.35;

// The normalised textures side by side: a grid of tiles (texture_sheet_layout), each texture (square,
// 8/16-bit, grey/BGR/BGRA, any size) scaled to `tile_px` and labelled with its name; texels whose
// state (TexelState, texture_bake.h) is not `seen` or `no_surface` tinted kUnseenTexelTint (so the
// filled-from-neutral parts are visible), when `states[i]` is not empty (CV_8U, the texture's size).
// `states` is empty or one per texture. `tile_px` in [32, 4096] (usage). Returns CV_8UC3 of the
// layout's size.
cv::Mat draw_textures_side_by_side(const std::vector<std::string>& names, const std::vector<cv::Mat>& textures,
                                   const std::vector<cv::Mat>& states, int tile_px = 256);

}  // namespace facecap::fusion
