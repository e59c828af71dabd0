#include "photo_flow.h"

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

namespace facecap::fusion {
namespace {

cv::Mat grey(const cv::Mat& photo) {
  cv::Mat out;
  if (photo.channels() == 3) cv::cvtColor(photo, out, cv::COLOR_BGR2GRAY);
  else out = photo;
  if (out.depth() != CV_8U) out.convertTo(out, CV_8U, out.depth() == CV_16U ? 1.0 / 257 : 1.0);
  return out;
}

cv::Mat dense_flow(const cv::Mat& from, const cv::Mat& to) {
  cv::Ptr<cv::DISOpticalFlow> dis = cv::DISOpticalFlow::create(cv::DISOpticalFlow::PRESET_MEDIUM);
  dis->setFinestScale(0);  // patches searched at full resolution too: skin moves by fractions of a pixel
  cv::Mat flow;
  dis->calc(from, to, flow);
  return flow;  // CV_32FC2: from(x, y) is to(x + u, y + v)
}

// Bilinear lookup; false outside the map.
bool flow_at(const cv::Mat& flow, const Eigen::Vector2d& p, Eigen::Vector2d* out) {
  const int x0 = static_cast<int>(std::floor(p.x())), y0 = static_cast<int>(std::floor(p.y()));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= flow.cols || y0 + 1 >= flow.rows) return false;
  const double fx = p.x() - x0, fy = p.y() - y0;
  const auto at = [&](int x, int y) {
    const cv::Vec2f v = flow.at<cv::Vec2f>(y, x);
    return Eigen::Vector2d(v[0], v[1]);
  };
  *out = (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x0 + 1, y0)) + fy * ((1 - fx) * at(x0, y0 + 1) + fx * at(x0 + 1, y0 + 1));
  return true;
}

}  // namespace

std::vector<FlowTarget> flow_targets(const FitResult& neutral, const cv::Mat& neutral_photo, const cv::Mat& take_photo,
                                     const CameraModel& camera, double consistency_px) {
  const cv::Mat from = grey(neutral_photo), to = grey(take_photo);
  const cv::Mat forward = dense_flow(from, to);
  const cv::Mat backward = dense_flow(to, from);
  Eigen::Matrix3Xf normals;
  blend::compute_normals(neutral.mesh.positions, neutral.mesh.triangles, &normals);

  std::vector<FlowTarget> targets;
  for (int i = 0; i < neutral.mesh.vertex_count(); ++i) {
    if (neutral.sources[i] != VertexSource::scan) continue;
    const Eigen::Vector3d v = neutral.mesh.positions.col(i).cast<double>();
    // Facing the camera by more than ~10 degrees: grazing skin moves unreliably in the flow. (A
    // stricter 60 degrees helps the jaw of an open mouth but loses more elsewhere.)
    if (normals.col(i).cast<double>().normalized().dot(v.normalized()) > -0.17) continue;
    const auto p = camera.project(v);
    Eigen::Vector2d f, b;
    if (!p || !flow_at(forward, *p, &f) || !flow_at(backward, *p + f, &b)) continue;
    if ((f + b).norm() > consistency_px) continue;
    targets.push_back({i, *p + f});
  }
  return targets;
}

}  // namespace facecap::fusion
