#include "facecap/sim/lens.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "facecap/core/error.h"

namespace facecap::sim {

LensView make_lens_view(const CameraModel& model, int supersample) {
  if (const std::string why = model.validate(); !why.empty())
    throw Error(ErrorKind::usage, "sim camera", why);
  if (supersample < 1 || supersample > 8) throw Error(ErrorKind::usage, "--supersample", "must be 1..8");
  LensView view;
  view.model = model;
  view.supersample = supersample;
  const int w = model.width(), h = model.height(), ss = supersample;
  // The field the lens sees: undistort the sensor border (a little beyond it, for the filter).
  double x_min = 1e9, x_max = -1e9, y_min = 1e9, y_max = -1e9;
  auto extend = [&](double u, double v) {
    if (auto n = model.undistort({u, v}, 1e-6)) {
      x_min = std::min(x_min, n->x()), x_max = std::max(x_max, n->x());
      y_min = std::min(y_min, n->y()), y_max = std::max(y_max, n->y());
    }
  };
  for (int i = 0; i <= 64; ++i) {
    const double u = -2.0 + (w + 3.0) * i / 64.0, v = -2.0 + (h + 3.0) * i / 64.0;
    extend(u, -2.0), extend(u, h + 1.0), extend(-2.0, v), extend(w + 1.0, v);
  }
  if (!(x_max > x_min) || !(y_max > y_min))
    throw Error(ErrorKind::usage, "sim camera", "lens distortion is not invertible over the sensor");
  view.pinhole.fx = model.fx() * ss;
  view.pinhole.fy = model.fy() * ss;
  view.pinhole.cx = -x_min * view.pinhole.fx + 2;
  view.pinhole.cy = -y_min * view.pinhole.fy + 2;
  view.pinhole.width = static_cast<int>(std::ceil((x_max - x_min) * view.pinhole.fx)) + 5;
  view.pinhole.height = static_cast<int>(std::ceil((y_max - y_min) * view.pinhole.fy)) + 5;
  view.map_x.create(h * ss, w * ss, CV_32F);
  view.map_y.create(h * ss, w * ss, CV_32F);
  cv::parallel_for_(cv::Range(0, h * ss), [&](const cv::Range& range) {
    for (int j = range.start; j < range.end; ++j) {
      float* mx = view.map_x.ptr<float>(j);
      float* my = view.map_y.ptr<float>(j);
      // Sub-pixel centre (i, j) of an ss x ss grid lies at ((i + 0.5) / ss - 0.5) in sensor pixels.
      const double v = (j + 0.5) / ss - 0.5;
      for (int i = 0; i < w * ss; ++i) {
        const double u = (i + 0.5) / ss - 0.5;
        const auto n = model.undistort({u, v}, 1e-7);
        if (!n) {
          mx[i] = my[i] = -1000.f;
          continue;
        }
        const cv::Point2d p = view.pinhole_pixel(n->x(), n->y());
        mx[i] = static_cast<float>(p.x);
        my[i] = static_cast<float>(p.y);
      }
    }
  });
  return view;
}

cv::Mat through_lens(const LensView& view, const cv::Mat& pinhole_image) {
  cv::Mat fine, out;
  cv::remap(pinhole_image, fine, view.map_x, view.map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
  if (view.supersample == 1) return fine;
  cv::resize(fine, out, cv::Size(view.model.width(), view.model.height()), 0, 0, cv::INTER_AREA);
  return out;
}

}  // namespace facecap::sim
