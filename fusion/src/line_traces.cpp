#include "line_traces.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc.hpp>

namespace facecap::fusion::internal {
namespace {

int neighbours(const cv::Mat& skeleton, int x, int y) {
  int n = 0;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      if ((dx == 0 && dy == 0) || x + dx < 0 || y + dy < 0 || x + dx >= skeleton.cols || y + dy >= skeleton.rows)
        continue;
      n += skeleton.at<std::uint8_t>(y + dy, x + dx) != 0;
    }
  return n;
}

// Removes the pixels where three or more branches meet, so every component is a simple curve.
cv::Mat cut_at_junctions(const cv::Mat& skeleton) {
  cv::Mat cut = skeleton.clone();
  for (int y = 0; y < skeleton.rows; ++y)
    for (int x = 0; x < skeleton.cols; ++x)
      if (skeleton.at<std::uint8_t>(y, x) && neighbours(skeleton, x, y) > 2) cut.at<std::uint8_t>(y, x) = 0;
  return cut;
}

// Canny's non-maximum suppression across the line: a pixel stays only where the strength peaks
// along the line's normal, so a wide furrow thins to its centre line without side branches.
cv::Mat centre_line(const cv::Mat& strength, const cv::Mat& direction) {
  cv::Mat out = strength.clone();
  auto at = [&](int x, int y) {
    return strength.at<float>(std::clamp(y, 0, strength.rows - 1), std::clamp(x, 0, strength.cols - 1));
  };
  for (int y = 0; y < strength.rows; ++y)
    for (int x = 0; x < strength.cols; ++x) {
      const float s = strength.at<float>(y, x);
      if (s <= 0) continue;
      const cv::Vec2f d = direction.at<cv::Vec2f>(y, x);
      const int nx = int(std::lround(-d[1])), ny = int(std::lround(d[0]));
      if (s < at(x + nx, y + ny) || s < at(x - nx, y - ny)) out.at<float>(y, x) = 0;
    }
  return out;
}

// Canny's hysteresis: pixels above half the threshold that are connected to one above it, so a
// furrow that fades for a few pixels along its length stays one line.
cv::Mat hysteresis(const cv::Mat& strength, double threshold) {
  cv::Mat weak = strength > 0.5 * threshold;
  cv::Mat labels;
  const int count = cv::connectedComponents(weak, labels, 8, CV_32S);
  std::vector<std::uint8_t> strong(std::size_t(std::max(count, 1)), 0);
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x)
      if (strength.at<float>(y, x) > threshold) strong[std::size_t(labels.at<int>(y, x))] = 1;
  cv::Mat out = cv::Mat::zeros(strength.size(), CV_8UC1);
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x)
      if (const int label = labels.at<int>(y, x); label > 0 && strong[std::size_t(label)]) out.at<std::uint8_t>(y, x) = 255;
  return out;
}

}  // namespace

std::vector<LineTrace> trace_lines(const cv::Mat& strength, const cv::Mat& direction, const cv::Mat& mask,
                                   double min_strength, double min_length_px) {
  cv::Mat lines = hysteresis(centre_line(strength, direction), min_strength);
  if (!mask.empty()) lines &= mask != 0;
  cv::Mat skeleton;
  cv::ximgproc::thinning(lines, skeleton, cv::ximgproc::THINNING_ZHANGSUEN);
  const cv::Mat curves = cut_at_junctions(skeleton);
  cv::Mat labels;
  const int count = cv::connectedComponents(curves, labels, 8, CV_32S);
  std::vector<LineTrace> traces(std::size_t(std::max(count, 1)));
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x)
      if (const int label = labels.at<int>(y, x); label > 0) {
        traces[std::size_t(label)].pixels.emplace_back(x, y);
        traces[std::size_t(label)].mean_strength += strength.at<float>(y, x);
      }
  std::vector<LineTrace> out;
  for (LineTrace& trace : traces) {
    if (trace.pixels.empty() || trace.length_px() < min_length_px) continue;
    trace.mean_strength /= trace.length_px();
    out.push_back(std::move(trace));
  }
  return out;
}

Axis principal_axis(const std::vector<cv::Point>& pixels) {
  cv::Mat data(int(pixels.size()), 2, CV_32F);
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    data.at<float>(int(i), 0) = float(pixels[i].x);
    data.at<float>(int(i), 1) = float(pixels[i].y);
  }
  const cv::PCA pca(data, cv::noArray(), cv::PCA::DATA_AS_ROW, 1);
  Axis axis{{pca.mean.at<float>(0), pca.mean.at<float>(1)},
            {pca.eigenvectors.at<float>(0, 0), pca.eigenvectors.at<float>(0, 1)}};
  // One orientation for every axis (left to right, or top to bottom for vertical lines), so the
  // polylines of one region run the same way in every target.
  if (axis.direction.x < -1e-6f || (std::abs(axis.direction.x) <= 1e-6f && axis.direction.y < 0))
    axis.direction = -axis.direction;
  return axis;
}

std::vector<cv::Point2f> polyline_along(const std::vector<cv::Point>& pixels, const Axis& axis, int count) {
  std::vector<float> along(pixels.size());
  for (std::size_t i = 0; i < pixels.size(); ++i)
    along[i] = (cv::Point2f(pixels[i]) - axis.centre).dot(axis.direction);
  const auto [lo, hi] = std::minmax_element(along.begin(), along.end());
  const float first = *lo, span = std::max(*hi - *lo, 1e-3f);
  // Each point sits at its place on the axis, offset across it by the mean offset of the pixels
  // within a tenth of the span (at least a pixel), so that a curved line keeps its bend and the ends
  // are not one noisy pixel.
  const float half_window = std::max(0.1f * span, 1.0f);
  const cv::Point2f normal(-axis.direction.y, axis.direction.x);
  std::vector<cv::Point2f> out;
  for (int k = 0; k < count; ++k) {
    const float at = first + span * float(k) / float(count - 1);
    double offset = 0;
    int n = 0;
    for (std::size_t i = 0; i < pixels.size(); ++i)
      if (std::abs(along[i] - at) <= half_window) {
        offset += (cv::Point2f(pixels[i]) - axis.centre).dot(normal);
        ++n;
      }
    out.push_back(axis.centre + axis.direction * at + normal * float(n > 0 ? offset / n : 0.0));
  }
  return out;
}

}  // namespace facecap::fusion::internal
