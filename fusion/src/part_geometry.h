#pragma once
// What the eyeball and mouth-interior generators share: reading vertices of the wireframe, the
// outward normal of a boundary loop, rigid motions between two fits, and building the parts'
// meshes with their triangles facing the right way.

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "facecap/blend/mesh.h"
#include "facecap/core/rigid3.h"
#include "facecap/fusion/wireframe.h"

namespace facecap::fusion {

// Throws facecap::Error (inconsistent, subject `who`) unless `positions` has one column per
// wireframe vertex.
void check_vertex_count(const StandardWireframe& wireframe, const Eigen::Matrix3Xf& positions, const std::string& who);

// The columns `vertices` of `positions`, in double.
Eigen::Matrix3Xd gather(const Eigen::Matrix3Xf& positions, const std::vector<int>& vertices);

// The mean of the mesh's outward vertex normals over a region (the wireframe's triangles run
// counter-clockwise seen from outside), normalised: the direction the lids or the lips face. A
// plane fitted to a boundary loop would not do: the mouth's margin is a slit that curves back
// towards the corners, flatter across than along its depth.
Eigen::Vector3d mean_outward_normal(const StandardWireframe& wireframe, const Eigen::Matrix3Xf& positions, FaceRegion region);

// The rigid motion that best takes `vertices` of `from` onto the same vertices of `to` (least
// squares, no scale: Umeyama).
Rigid3d rigid_motion(const Eigen::Matrix3Xf& from, const Eigen::Matrix3Xf& to, const std::vector<int>& vertices);

// Turns every triangle of `mesh` so that its normal agrees with `outward(centroid)`.
void orient_triangles(blend::Mesh* mesh, const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& outward);

// A disc of texture space meshed as a pole (uv (0.5, 0.5)) and rings at radii `ring_rho` (in
// (0, 1), increasing) of `segments` vertices each, every vertex placed at surface(uv), triangles
// turned along `outward`.
blend::Mesh polar_grid_mesh(const std::vector<double>& ring_rho, int segments,
                            const std::function<Eigen::Vector3d(const Eigen::Vector2d&)>& surface,
                            const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& outward);

}  // namespace facecap::fusion
