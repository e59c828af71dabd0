#include "blend_checks.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace facecap::test {
namespace {

double luminance(const cv::Vec3b& bgr) { return std::round(0.299 * bgr[2] + 0.587 * bgr[1] + 0.114 * bgr[0]); }

}  // namespace

ErrorKind model_read_error(const std::filesystem::path& dir, std::string* message) {
  try {
    blend::read_model_dir(dir);
  } catch (const Error& e) {
    *message = e.what();
    return e.kind();
  }
  return ErrorKind::internal;
}

cv::Mat reference_texture_rule(blend::TextureMethod method, const cv::Mat& n, const std::vector<cv::Mat>& faces,
                               const std::vector<float>& w, double threshold) {
  cv::Mat out(n.size(), CV_8UC3);
  double sum = 0, rmax = 0;
  for (float r : w) {
    sum += r;
    rmax = std::max(rmax, static_cast<double>(r));
  }
  for (int y = 0; y < n.rows; ++y) {
    for (int x = 0; x < n.cols; ++x) {
      const cv::Vec3b rn = n.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c) {
        double value = 0;
        if (method == blend::TextureMethod::diff) {
          value = rn[c];
          for (std::size_t i = 0; i < faces.size(); ++i) value += w[i] * (faces[i].at<cv::Vec3b>(y, x)[c] - static_cast<double>(rn[c]));
          value = std::clamp(value, 0.0, 255.0);
        } else {
          double num = (1 - rmax) * rn[c];
          for (std::size_t i = 0; i < faces.size(); ++i) {
            const cv::Vec3b ri = faces[i].at<cv::Vec3b>(y, x);
            const bool wrinkle = std::abs(luminance(ri) - luminance(rn)) > threshold;
            const double v = method == blend::TextureMethod::rgb || wrinkle ? ri[c] : rn[c];
            num += w[i] * v;
          }
          value = num / (sum + (1 - rmax));
        }
        out.at<cv::Vec3b>(y, x)[c] = static_cast<uchar>(std::lround(value));
      }
    }
  }
  return out;
}

double max_level_difference(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  double mx = 0;
  cv::minMaxLoc(d.reshape(1), nullptr, &mx);
  return mx;
}

cv::Mat luminance_image(const cv::Mat& bgr) {
  cv::Mat f, y;
  bgr.convertTo(f, CV_32F);
  cv::cvtColor(f, y, cv::COLOR_BGR2GRAY);
  return y;
}

float sample_at(const cv::Mat& image, cv::Point2f p) {
  cv::Mat patch;
  cv::getRectSubPix(image, {1, 1}, p, patch, CV_32F);
  return patch.at<float>(0, 0);
}

double distance_to_polyline(const cv::Point2f& p, const blend::Polyline& line) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j + 1 < line.size(); ++j) {
    const cv::Point2f a = line[j], ab = line[j + 1] - line[j];
    const float len2 = ab.dot(ab);
    const float u = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0f, 1.0f) : 0.0f;
    best = std::min(best, cv::norm(p - (a + u * ab)));
  }
  return best;
}

std::vector<std::pair<cv::Point2f, cv::Point2f>> axis_stations(const blend::Polyline& axis, int count, float from, float to) {
  const blend::Polyline dense = blend::resample_polyline(axis, 201);
  std::vector<std::pair<cv::Point2f, cv::Point2f>> out;
  for (int k = 0; k < count; ++k) {
    const int j = std::clamp(static_cast<int>(std::lround((from + (to - from) * k / (count - 1)) * 200)), 1, 199);
    cv::Point2f t = dense[static_cast<std::size_t>(j + 1)] - dense[static_cast<std::size_t>(j - 1)];
    t *= 1.0f / std::hypot(t.x, t.y);
    out.emplace_back(dense[static_cast<std::size_t>(j)], cv::Point2f(-t.y, t.x));
  }
  return out;
}

float ridge_offset(const cv::Mat& blend_y, const cv::Mat& neutral_y, cv::Point2f at, cv::Point2f normal, float reach,
                   float* depth) {
  const float step = 0.25f;
  std::vector<float> profile;
  for (float d = -reach; d <= reach + 1e-3f; d += step) profile.push_back(sample_at(blend_y, at + d * normal) - sample_at(neutral_y, at + d * normal));
  const auto it = std::min_element(profile.begin(), profile.end());
  const int i = static_cast<int>(it - profile.begin());
  float offset = -reach + step * static_cast<float>(i);
  if (i > 0 && i + 1 < static_cast<int>(profile.size())) {
    const float a = profile[static_cast<std::size_t>(i - 1)], b = *it, c = profile[static_cast<std::size_t>(i + 1)];
    if (a + c - 2 * b > 0) offset += step * 0.5f * (a - c) / (a + c - 2 * b);
  }
  if (depth) *depth = *it;
  return offset;
}

blend::Polyline weighted_axis(const blend::Model& model, const blend::WrinkleRegion& region, const std::vector<float>& weights) {
  constexpr int kPoints = 128;
  const blend::Polyline rest = blend::resample_polyline(region.neutral, kPoints);
  blend::Polyline axis = rest;
  bool any = false;
  for (const auto& [name, line] : region.targets) {
    const float w = weights[static_cast<std::size_t>(model.find(name))];
    if (w == 0) continue;
    any = true;
    const blend::Polyline own = blend::resample_polyline(line, kPoints);
    for (std::size_t k = 0; k < axis.size(); ++k) axis[k] += w * (own[k] - rest[k]);
  }
  return any ? axis : blend::Polyline{};
}

SeamFigures seam_figures(const blend::Model& model, const std::vector<std::vector<float>>& weight_sets, double feather,
                         double isolation_px, double max_skin_change, blend::TextureMethod method) {
  const cv::Mat yn = luminance_image(model.neutral.texture);
  std::vector<cv::Mat> yt;
  for (const blend::Face& f : model.targets) yt.push_back(luminance_image(f.texture));
  blend::TextureBlendOptions o;
  o.method = method;
  o.feather = feather;
  const float h = static_cast<float>(o.strip_width_px / 2);
  std::vector<double> profile(static_cast<std::size_t>(2 * (h + 4)) + 1, 0.0);
  for (const auto& w : weight_sets) {
    const cv::Mat y = luminance_image(blend::blend_texture(model, w, o));
    std::vector<blend::Polyline> axes;
    for (const blend::WrinkleRegion& r : model.wrinkles.regions) {
      blend::Polyline axis = weighted_axis(model, r, w);
      if (!axis.empty()) axes.push_back(std::move(axis));
    }
    for (std::size_t a = 0; a < axes.size(); ++a) {
      std::vector<std::pair<cv::Point2f, cv::Point2f>> kept;
      for (const auto& station : axis_stations(axes[a], 25, 0.2f, 0.8f)) {
        bool isolated = true;
        for (std::size_t b = 0; b < axes.size() && isolated; ++b)
          if (b != a && distance_to_polyline(station.first, axes[b]) < isolation_px) isolated = false;
        // The skin around the strip's edge as the weighted targets show it: where they change it
        // (beyond their wrinkles), the strip necessarily cuts that change off.
        for (std::size_t i = 0; i < w.size() && isolated; ++i) {
          if (w[i] == 0) continue;
          for (float d = h - 1.0f; d <= h + 4.0f && isolated; d += 1.0f)
            for (float side : {-1.0f, 1.0f}) {
              const cv::Point2f q = station.first + side * d * station.second;
              if (std::abs(sample_at(yt[i], q) - sample_at(yn, q)) > max_skin_change) isolated = false;
            }
        }
        if (isolated) kept.push_back(station);
      }
      if (kept.empty()) continue;
      for (float d = 0; d <= h + 4.0f; d += 0.5f) {
        double sum = 0;
        for (const auto& [p, nrm] : kept)
          for (float side : {-1.0f, 1.0f}) {
            const cv::Point2f q = p + side * d * nrm;
            sum += std::abs(sample_at(y, q + 0.5f * nrm) - sample_at(y, q - 0.5f * nrm));
          }
        profile[static_cast<std::size_t>(2 * d)] += sum / (2.0 * static_cast<double>(kept.size()));
      }
    }
  }
  SeamFigures f;
  for (float d = h - 1.0f; d <= h + 1.0f; d += 0.5f) f.edge = std::max(f.edge, profile[static_cast<std::size_t>(2 * d)]);
  for (float d = h + 1.5f; d <= h + 4.0f; d += 0.5f) f.skin = std::max(f.skin, profile[static_cast<std::size_t>(2 * d)]);
  return f;
}

}  // namespace facecap::test
