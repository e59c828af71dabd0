#include "facecap/blend/turntable.h"

#include <cmath>
#include <numbers>

#include "facecap/blend/sheet.h"
#include "facecap/core/error.h"

namespace facecap::blend {

Viewpoint view_from(const std::optional<Viewpoint>& photo, const Mesh& neutral, int size) {
  Viewpoint v;
  if (photo) {
    v.camera = scale_camera(photo->camera, size);
    v.camera_from_model = photo->camera_from_model;
  } else {
    v.camera = render::framing_camera(neutral, size, size, &v.camera_from_model);
  }
  return v;
}

cv::Mat render_turntable(const Mesh& mesh, const cv::Mat& texture, const Viewpoint& viewpoint,
                         const TurntableOptions& options, std::span<const render::TexturedMesh> parts) {
  if (options.views < 1) throw Error(ErrorKind::usage, "turntable", "needs at least 1 view");
  if (!std::isfinite(options.yaw_deg) || !std::isfinite(options.sweep_deg))
    throw Error(ErrorKind::usage, "turntable", "yaw and sweep must be numbers of degrees");
  std::vector<render::TexturedMesh> scene{{&mesh, &texture}};
  scene.insert(scene.end(), parts.begin(), parts.end());
  const CameraModel& cam = viewpoint.camera;
  const int views = options.views;
  cv::Mat strip(cam.height(), cam.width() * views, CV_8UC3);
  for (int v = 0; v < views; ++v) {
    const double offset = views > 1 ? -options.sweep_deg / 2 + options.sweep_deg * v / (views - 1) : 0.0;
    const double yaw = (options.yaw_deg + offset) * std::numbers::pi / 180.0;
    const cv::Mat view = render::render_meshes(scene, cam, render::turntable_pose(mesh, viewpoint.camera_from_model, yaw),
                                               options.render);
    view.copyTo(strip(cv::Rect(v * cam.width(), 0, cam.width(), cam.height())));
  }
  return strip;
}

}  // namespace facecap::blend
