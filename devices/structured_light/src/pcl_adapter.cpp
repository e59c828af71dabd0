// The range scan as an organised PCL cloud.
#include "facecap/structured_light/pcl_adapter.h"

#include <limits>

namespace facecap::structured_light {

pcl::PointCloud<pcl::PointXYZINormal> to_pcl(const RangeScan& scan) {
  pcl::PointCloud<pcl::PointXYZINormal> cloud(static_cast<std::uint32_t>(scan.xyz.cols),
                                              static_cast<std::uint32_t>(scan.xyz.rows));
  cloud.is_dense = false;
  for (int y = 0; y < scan.xyz.rows; ++y)
    for (int x = 0; x < scan.xyz.cols; ++x) {
      pcl::PointXYZINormal& q = cloud.at(x, y);
      const cv::Vec3f& p = scan.xyz.at<cv::Vec3f>(y, x);
      const cv::Vec3f& n = scan.normal.at<cv::Vec3f>(y, x);
      q.x = p[0];
      q.y = p[1];
      q.z = p[2];
      q.intensity = scan.intensity.at<float>(y, x);
      q.normal_x = n[0];
      q.normal_y = n[1];
      q.normal_z = n[2];
      q.curvature = 0;
    }
  return cloud;
}

}  // namespace facecap::structured_light
