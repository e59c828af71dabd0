#pragma once
// The range scan as a PCL point cloud. The only header of this library that includes PCL (PCL's
// headers compile slowly): include it only where a PCL cloud is wanted, and link
// facecap::structured_light_pcl.

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "facecap/structured_light/triangulate.h"

namespace facecap::structured_light {

// An organised cloud (width x height of the camera, is_dense false): NaN points where the scan has
// none, intensity from the white frame, normal_x/y/z from the scan (NaN where unknown), curvature 0.
// Rig frame, metres.
pcl::PointCloud<pcl::PointXYZINormal> to_pcl(const RangeScan& scan);

}  // namespace facecap::structured_light
