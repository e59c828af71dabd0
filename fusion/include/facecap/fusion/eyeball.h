#pragma once
// An eyeball behind one of the standard wireframe's lid openings: placed from the lid margin (the
// boundary loop the wireframe leaves open, which holds the iBUG eye points), meshed as a sphere of
// an adult eyeball's size, and textured from the neutral's photo through the opening.
//
// Placement: the globe's axis is the direction the lids face (the mean outward normal of the
// wireframe's eye region about the opening); its front pole starts at the margin's centroid (the corneal apex is about level with
// the lid opening) and the globe is pushed back along the axis until every margin vertex lies at
// least `lid_clearance_m` outside it, so the globe never pokes through the lids.
//
// Texture layout (azimuthal, about the axis): texture centre = the front pole, radius rho in the
// texture (0 at the centre, 1 at the inscribed circle's edge) runs linearly with the angle theta
// from the axis up to kSphereRho at theta = kSphereThetaDeg (just past the equator); beyond it a
// skirt (the conjunctiva round the globe) runs outwards to 2 radii from the axis, sloping back,
// so that the corners of a lid opening wider than the globe show it rather than what lies behind
// the face. u runs along `right`, v along `down` (the mesh frame's x and y turned onto the plane
// across the axis), so an upright photo gives an upright texture.

#include <string>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "facecap/blend/mesh.h"
#include "facecap/core/camera_model.h"
#include "facecap/core/rigid3.h"
#include "facecap/fusion/wireframe.h"

namespace facecap::fusion {

struct EyeballOptions {
  double diameter_m = 0.024;          // an adult eyeball (axial length ~24 mm)
  double iris_diameter_m = 0.012;     // the visible iris, for the fill of what the lids hide
  double pupil_diameter_m = 0.004;
  double lid_clearance_m = 0.0005;    // every lid-margin vertex at least this far outside the globe
  int texture_size = 512;             // texels on a side
  double lid_margin_px = 1.5;         // photo samples at least this far inside the projected opening
  bool IsValid(std::string* error) const;
};

inline constexpr double kSphereThetaDeg = 100;  // where the globe ends and the skirt begins
inline constexpr double kSphereRho = 0.8;       // that angle's radius in the texture layout

struct EyeballPlacement {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // mesh frame, metres
  Eigen::Vector3d axis = -Eigen::Vector3d::UnitZ();  // unit, out of the face through the opening
  Eigen::Vector3d right = Eigen::Vector3d::UnitX();  // unit, across the axis: the texture's u
  Eigen::Vector3d down = Eigen::Vector3d::UnitY();   // unit, right x axis: the texture's v
  double radius = 0.012;
  Eigen::Vector3d opening_centre = Eigen::Vector3d::Zero();  // centroid of the lid margin
  // How far the centre lies behind the opening's centroid along the axis.
  double depth_behind_opening() const { return (opening_centre - centre).dot(axis); }
};

// Places the eyeball behind `loop` ("eye_left" or "eye_right", a boundary loop of `wireframe`) of
// the mesh `positions` (wireframe topology). Throws facecap::Error (inconsistent) for positions of
// another vertex count, (usage) for invalid options or another loop name.
EyeballPlacement place_eyeball(const StandardWireframe& wireframe, const Eigen::Matrix3Xf& positions, const std::string& loop,
                               const EyeballOptions& options = {});

// The point of the globe (or of its skirt) that texture coordinate `uv` shows.
Eigen::Vector3d eyeball_surface_point(const EyeballPlacement& placement, const Eigen::Vector2d& uv);

// The globe and its skirt as a mesh (about 1000 vertices), uvs in the layout above, triangles
// counter-clockwise seen from outside (the skirt's seen from the front).
blend::Mesh eyeball_mesh(const EyeballPlacement& placement);

struct EyeTexture {
  cv::Mat texture;           // CV_8UC3 (BGR), options.texture_size square
  cv::Mat seen;              // CV_8U, 255 where the texel was sampled from the photo
  double seen_fraction = 0;  // of the globe's front half (theta < 90 deg)
  cv::Vec3f iris{0, 0, 0};   // BGR median of the seen iris ring (between pupil and iris edge)
  cv::Vec3f sclera{0, 0, 0}; // BGR median of the seen sclera, or the default when none is seen
};

// Samples `photo` (CV_8UC3) through `camera` at `camera_from_mesh` where the front of the globe
// is seen through the projected lid margin `loop` (at least lid_margin_px inside it); fills
// what the lids hide ring by ring about the axis (the median of the seen texels at the same angle
// from the axis; the iris's colour inside the iris, the sclera's outside where a ring is not seen
// at all), and the skirt with the sclera in shadow. Deterministic. Throws facecap::Error
// (inconsistent) for a photo of another size than the camera's or not 8-bit RGB.
EyeTexture sample_eye_texture(const StandardWireframe& wireframe, const Eigen::Matrix3Xf& positions, const std::string& loop,
                              const EyeballPlacement& placement, const cv::Mat& photo, const CameraModel& camera,
                              const Rigid3d& camera_from_mesh, const EyeballOptions& options = {});

}  // namespace facecap::fusion
