#include "facecap/core/opencv_camera.h"

namespace facecap {

cv::Mat opencv_camera_matrix(const CameraModel& m) {
  return (cv::Mat_<double>(3, 3) << m.fx(), 0, m.cx(), 0, m.fy(), m.cy(), 0, 0, 1);
}

cv::Mat opencv_distortion(const CameraModel& m) {
  const auto& p = m.params();
  return (cv::Mat_<double>(1, 5) << p[CameraModel::kK1], p[CameraModel::kK2], p[CameraModel::kP1], p[CameraModel::kP2],
          p[CameraModel::kK3]);
}

void to_opencv_pose(const Rigid3d& camera_from_object, cv::Mat& rvec, cv::Mat& tvec) {
  const Eigen::AngleAxisd aa(camera_from_object.rotation);
  const Eigen::Vector3d r = aa.axis() * aa.angle();
  const Eigen::Vector3d& t = camera_from_object.translation;
  rvec = (cv::Mat_<double>(3, 1) << r.x(), r.y(), r.z());
  tvec = (cv::Mat_<double>(3, 1) << t.x(), t.y(), t.z());
}

Rigid3d from_opencv_pose(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat r, t;
  rvec.convertTo(r, CV_64F);
  tvec.convertTo(t, CV_64F);
  const Eigen::Vector3d axis_angle(r.at<double>(0), r.at<double>(1), r.at<double>(2));
  const double angle = axis_angle.norm();
  const Eigen::Quaterniond q =
      angle > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis_angle / angle)) : Eigen::Quaterniond::Identity();
  return Rigid3d(q, Eigen::Vector3d(t.at<double>(0), t.at<double>(1), t.at<double>(2)));
}

}  // namespace facecap
