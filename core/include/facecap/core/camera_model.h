#pragma once
// Pinhole camera with Brown-Conrady distortion (OpenCV's k1 k2 p1 p2 k3), and the projector as
// an inverse camera: the same model maps a point to the projector pixel that lights it.
//
// Frames: a device frame has x right, y down, z forward (out of the lens).
// Pixels: the centre of the top-left pixel is (0, 0) (docs/architecture.md).
//
// The static templates take a plain parameter array so that Ceres can differentiate them with
// ceres::Jet; the member functions are the double-precision conveniences built on them.

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>

namespace facecap {

class CameraModel {
 public:
  // Layout of the parameter array: fx fy cx cy k1 k2 p1 p2 k3.
  static constexpr int kNumParams = 9;
  enum Index { kFx = 0, kFy, kCx, kCy, kK1, kK2, kP1, kP2, kK3 };
  using Params = std::array<double, kNumParams>;

  CameraModel() = default;
  CameraModel(int width, int height, const Params& params) : width_(width), height_(height), params_(params) {}

  int width() const { return width_; }
  int height() const { return height_; }
  const Params& params() const { return params_; }
  Params& params() { return params_; }
  double fx() const { return params_[kFx]; }
  double fy() const { return params_[kFy]; }
  double cx() const { return params_[kCx]; }
  double cy() const { return params_[kCy]; }

  // Empty when the model is usable; otherwise what is wrong with it (sizes, focal lengths).
  std::string validate() const;

  // Applies the lens distortion to normalised image coordinates (x/z, y/z).
  template <typename T>
  static void distort(const T* params, const T& x, const T& y, T* xd, T* yd) {
    const T r2 = x * x + y * y;
    const T radial = T(1) + r2 * (params[kK1] + r2 * (params[kK2] + r2 * params[kK3]));
    const T two_xy = T(2) * x * y;
    *xd = x * radial + params[kP1] * two_xy + params[kP2] * (r2 + T(2) * x * x);
    *yd = y * radial + params[kP1] * (r2 + T(2) * y * y) + params[kP2] * two_xy;
  }

  // Pixel of a point given in the device frame. Points at or behind the lens plane have no pixel:
  // the function then returns false and leaves `pixel` unchanged.
  template <typename T>
  static bool project(const T* params, const T* point, T* pixel) {
    if (!(point[2] > T(0))) return false;
    const T x = point[0] / point[2];
    const T y = point[1] / point[2];
    T xd, yd;
    distort(params, x, y, &xd, &yd);
    pixel[0] = params[kFx] * xd + params[kCx];
    pixel[1] = params[kFy] * yd + params[kCy];
    return true;
  }

  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& point_in_device) const;

  // Undistorted normalised coordinates (x/z, y/z) of a pixel, found by Newton iteration on the
  // distortion until the reprojection is within `tolerance_px`. Empty when the iteration does not
  // converge, which happens only outside the region where the distortion is invertible.
  std::optional<Eigen::Vector2d> undistort(const Eigen::Vector2d& pixel, double tolerance_px = 1e-9) const;

  // The viewing ray through a pixel, as a direction in the device frame with z = 1.
  std::optional<Eigen::Vector3d> unproject(const Eigen::Vector2d& pixel) const;

  // True when a pixel position lies on the sensor: -0.5 <= u < width - 0.5, likewise v.
  bool in_image(const Eigen::Vector2d& pixel) const;

 private:
  int width_ = 0;
  int height_ = 0;
  Params params_{};
};

}  // namespace facecap
