#pragma once
// The fitting's first step (fitting.h): the standard wireframe warped onto one photo by its
// landmarks, then lifted onto the range surface along each vertex's ray.
//
// The wireframe's frontal projection (its x, y: the template faces a camera looking along +z) is
// mapped to the landmarks' undistorted normalised coordinates by a similarity and then a
// thin-plate spline through the valid landmarks, which gives each vertex its ray. Its depth is the
// range surface's along that ray, unless the ray misses the scan or meets it far from the
// template's shape there (through the mouth's or eyes' opening, off the face's edge): those
// vertices take the template's depth offset by the harmonic interpolation (mesh Laplacian) of the
// observed vertices' offsets from it, and are flagged interpolated.

#include <vector>

#include <Eigen/Core>

#include "facecap/fusion/fitting.h"

namespace facecap::fusion {

struct InitialWarp {
  Eigen::Matrix3Xd positions;         // photo camera frame, metres
  std::vector<VertexSource> sources;  // one per vertex
  double template_scale = 0;          // metres on the face per metre of the template
};

// Throws facecap::Error: inconsistent (fewer than six valid landmarks or all on a line),
// malformed (no vertex lands on the scan).
InitialWarp initial_warp(const StandardWireframe& wireframe, const PhotoLandmarks& landmarks, const RangeSurface& range,
                         double max_template_depth_gap_m, double max_depth_step_m);

}  // namespace facecap::fusion
