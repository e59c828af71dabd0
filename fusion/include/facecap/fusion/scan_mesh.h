#pragma once
// A range scan's organised grid as a triangle mesh: each 2x2 block of range-camera pixels that all
// have points gives two triangles, and a triangle is dropped where the surface breaks between its
// corners (a silhouette, the nose's side in front of the cheek), so that no skin is invented across
// a jump. A break: two corners whose depths differ by more than max_slope times the footprint of a
// pixel at their depth (depth / focal length) per pixel of separation, i.e. a surface steeper than
// atan(max_slope) to the image plane.

#include <vector>

#include "facecap/blend/mesh.h"
#include "facecap/core/camera_model.h"
#include "facecap/structured_light/triangulate.h"

namespace facecap::fusion {

struct ScanMesh {
  blend::Mesh mesh;        // positions (rig frame at the scan's instant) and triangles only
  std::vector<int> pixel;  // per vertex, its range-camera pixel as y * width + x
  long dropped_triangles = 0;
};

// `range_camera`: the model the scan was triangulated with (its focal length sets the footprint).
// max_slope 5: steeper than 79 degrees is a break; the face's own flanks at the range camera's
// 8 degrees off the photo axis stay below it.
ScanMesh scan_mesh(const structured_light::RangeScan& scan, const CameraModel& range_camera, double max_slope = 5.0);

}  // namespace facecap::fusion
