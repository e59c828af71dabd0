#pragma once
// Filling texels of a texture from the texels around them: the unseen parts of a texture that has no
// neutral to borrow from, and the gutter about the UV layout's islands, so that a bilinear or
// mipmapped lookup at a triangle's edge picks up the surface's colour and not the background.

#include <opencv2/core.hpp>

namespace facecap::fusion {

// Gives every texel where `holes` is non-zero the colour of the `known` texels around it, by
// push-pull: averages of the known texels over ever coarser levels, each hole taking the finest
// level's average that reaches it (smooth, with no streaks along a direction). `texture` is
// CV_8UC3; `known` and `holes` are CV_8U masks of its size. Holes with no known texel anywhere
// are left as they are. Throws facecap::Error (inconsistent) for sizes or types that do not match.
void fill_from_surroundings(cv::Mat* texture, const cv::Mat& known, const cv::Mat& holes);

// The gutter: texels within `width` texels (chessboard distance) of `surface` but outside it are
// filled from the surface (fill_from_surroundings). `width` 0 does nothing.
void add_gutter(cv::Mat* texture, const cv::Mat& surface, int width);

}  // namespace facecap::fusion
