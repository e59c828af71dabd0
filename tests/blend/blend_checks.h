#pragma once
// What the blend tests measure on the virtual rig's ground-truth model and on models derived from
// it: the texture rules recomputed from their formulas (blend/texture.h) (independently of the SIMD kernel), and
// the measures of where a wrinkle lies in a texture and whether a strip shows a seam.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "facecap/blend/model.h"
#include "facecap/blend/texture.h"
#include "facecap/blend/wrinkles.h"

#include "facecap/core/error.h"

namespace facecap::test {

// The kind of error read_model_dir throws for `dir`, its message in `message`; internal when it
// reads the model without complaint (so that the caller's expectation of a kind fails).
ErrorKind model_read_error(const std::filesystem::path& dir, std::string* message);

// rgb, diff or emphasis straight from the formulas of blend/texture.h, in double precision pixel by pixel.
cv::Mat reference_texture_rule(blend::TextureMethod method, const cv::Mat& neutral, const std::vector<cv::Mat>& faces,
                               const std::vector<float>& weights, double threshold);
// The largest difference of any channel of any pixel, in levels.
double max_level_difference(const cv::Mat& a, const cv::Mat& b);

// BT.601 luminance as CV_32F.
cv::Mat luminance_image(const cv::Mat& bgr);
// Bilinear sample of a CV_32F image at a sub-pixel point.
float sample_at(const cv::Mat& image, cv::Point2f p);

// The distance from `p` to the nearest point of a polyline's segments, in pixels.
double distance_to_polyline(const cv::Point2f& p, const blend::Polyline& line);

// `count` points along the middle of an axis (fractions `from`..`to` of its arc length), each with
// the unit normal there.
std::vector<std::pair<cv::Point2f, cv::Point2f>> axis_stations(const blend::Polyline& axis, int count, float from, float to);

// Where the darkest point of `blend - neutral` (luminance images) lies across the axis at a station,
// searched within +-`reach` px in quarter pixels and refined by a parabola: the signed offset in
// px, and the darkening there (negative when darker) in `depth`.
float ridge_offset(const cv::Mat& blend_y, const cv::Mat& neutral_y, cv::Point2f at, cv::Point2f normal, float reach,
                   float* depth);

// The ground-truth axis of a region under weights (one per model target): the model's polylines
// interpolated by the weights at equal fractions of arc length, A = A_n + sum_i R_i (A_i - A_n), at
// 128 points. Empty when no weighted target wrinkles the region.
blend::Polyline weighted_axis(const blend::Model& model, const blend::WrinkleRegion& region, const std::vector<float>& weights);

// The seam measure of the wrinkle rule over several blends of a model: the mean gradient across each
// wrinkled region's true axis, summed over the blends, at distances d from the axis; `edge` is its
// largest value across the strip's edge (h - 1 to h + 1 px, h the half width, where alpha reaches 0)
// and `skin` its largest in the skin just outside (h + 1.5 to h + 4 px, where the blend is the
// neutral's own skin). Inside h - 1 the wrinkles' own slopes dominate. Stations (25 between 20 % and
// 80 % of each axis) closer than `isolation_px` to another wrinkled axis are left out, so that a
// neighbouring wrinkle's own slopes are not taken for a seam; so are stations where a weighted target
// changes the skin's luminance by more than `max_skin_change` levels between h - 1 and h + 4 px
// (an expression that repaints the eye or the mouth next to a wrinkle), whose change a strip cuts off.
// `method` other than wrinkle measures the same places in a blend that pastes no strips.
struct SeamFigures {
  double edge = 0, skin = 0;
};
SeamFigures seam_figures(const blend::Model& model, const std::vector<std::vector<float>>& weight_sets, double feather,
                         double isolation_px = 0, double max_skin_change = 1e9,
                         blend::TextureMethod method = blend::TextureMethod::wrinkle);

}  // namespace facecap::test
