#include "facecap/fusion/texture_fill.h"

#include <vector>

#include <opencv2/imgproc.hpp>

#include "facecap/core/error.h"

namespace facecap::fusion {
namespace {

// One level of the pyramid: known colour times weight, and the weight (the share of known texels).
struct Level {
  cv::Mat weighted;  // CV_32FC3
  cv::Mat weight;    // CV_32F
};

cv::Mat normalised(const Level& level) {
  cv::Mat w3, out;
  cv::Mat safe = cv::max(level.weight, 1e-12);
  cv::merge(std::vector<cv::Mat>{safe, safe, safe}, w3);
  cv::divide(level.weighted, w3, out);
  return out;
}

}  // namespace

void fill_from_surroundings(cv::Mat* texture, const cv::Mat& known, const cv::Mat& holes) {
  if (texture->type() != CV_8UC3 || known.type() != CV_8U || holes.type() != CV_8U || known.size() != texture->size() ||
      holes.size() != texture->size())
    throw Error(ErrorKind::inconsistent, "texture fill", "needs an 8-bit colour texture and two 8-bit masks of its size");
  if (cv::countNonZero(known) == 0) return;
  std::vector<Level> pyramid(1);
  known.convertTo(pyramid[0].weight, CV_32F, 1.0 / 255.0);
  cv::threshold(pyramid[0].weight, pyramid[0].weight, 0, 1, cv::THRESH_BINARY);
  cv::Mat colour;
  texture->convertTo(colour, CV_32FC3);
  cv::Mat w3;
  cv::merge(std::vector<cv::Mat>{pyramid[0].weight, pyramid[0].weight, pyramid[0].weight}, w3);
  pyramid[0].weighted = colour.mul(w3);
  // Pull: halve until one texel is left; INTER_AREA averages, so the weight is the known share.
  while (pyramid.back().weight.cols > 1 || pyramid.back().weight.rows > 1) {
    const cv::Size half((pyramid.back().weight.cols + 1) / 2, (pyramid.back().weight.rows + 1) / 2);
    Level next;
    cv::resize(pyramid.back().weighted, next.weighted, half, 0, 0, cv::INTER_AREA);
    cv::resize(pyramid.back().weight, next.weight, half, 0, 0, cv::INTER_AREA);
    pyramid.push_back(std::move(next));
  }
  // Push: from the coarsest level down, a texel without known texels takes the level above's value.
  cv::Mat filled = normalised(pyramid.back());
  for (int l = static_cast<int>(pyramid.size()) - 2; l >= 0; --l) {
    const Level& level = pyramid[static_cast<std::size_t>(l)];
    cv::Mat up;
    cv::resize(filled, up, level.weight.size(), 0, 0, cv::INTER_LINEAR);
    filled = normalised(level);
    up.copyTo(filled, level.weight <= 0);
  }
  cv::Mat result;
  filled.convertTo(result, CV_8UC3);
  result.copyTo(*texture, holes != 0);
}

void add_gutter(cv::Mat* texture, const cv::Mat& surface, int width) {
  if (width <= 0) return;
  cv::Mat grown;
  const cv::Mat on_surface = surface != 0;
  cv::dilate(on_surface, grown, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * width + 1, 2 * width + 1)));
  fill_from_surroundings(texture, on_surface, grown & ~on_surface);
}

}  // namespace facecap::fusion
