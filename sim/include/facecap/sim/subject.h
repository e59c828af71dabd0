#pragma once
// The virtual subject: the real head scan shipped in assets/face/leeperrysmith-head ("Infinite,
// 3D Head Scan" by Lee Perry-Smith, CC BY 3.0), given its own identity and made to pull the
// expressions of the canonical names (blend/expressions.h).
//
// Head frame: origin at the tip of the neutral nose, x to the camera's right (the subject's
// left), y down, z into the head (away from a camera that faces the subject), metres. The scan
// is turned into this frame once at load; everything after works in it.
//
// Landmarks follow the 68-point iBUG order. They are an annotation of the scan in the reference
// view (a frontal render), assets/face/leeperrysmith-head/reference_landmarks.pts, each point cast
// onto the mesh along the view ray (docs/formats.md, "Virtual rig ground truth"). A landmark is a
// triangle and barycentric coordinates, so it moves with every deformation.

#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "facecap/blend/mesh.h"
#include "facecap/core/rigid3.h"
#include "facecap/sim/scene.h"
#include "facecap/sim/skin_tone.h"

namespace facecap::sim {

struct SurfacePoint {
  int triangle = -1;
  Eigen::Vector3f bary = Eigen::Vector3f::Zero();
};

// One wrinkle as a line on the skin.
struct WrinklePolyline {
  std::string region;  // "forehead", "glabella", "crows_feet_left", "nasolabial_right", ...
  std::vector<SurfacePoint> points;
};

// One take's face: deformed geometry, albedo with that expression's wrinkles and eyes, and the
// points a ground truth names.
struct FaceState {
  std::string expression;
  Eigen::Matrix3Xf positions;  // head frame, one column per rest_mesh() vertex
  Eigen::Matrix3Xf normals;
  cv::Mat albedo;  // CV_32FC3 linear
  std::vector<WrinklePolyline> wrinkles;
  double eye_openness = 1.0;  // 0 closed, 1 neutral, >1 wide
  // The 68 iBUG landmarks of this face: the rest ones, except the lid points (37, 38, 40, 41,
  // 43, 44, 46, 47), which sit on the lid margins of this face's eye opening (on the seam of the
  // closed lids when eye_openness is 0).
  std::vector<SurfacePoint> landmarks;
  // The mouth's inside (a closed bag behind the lips, not part of the scan's mesh): its vertices
  // in the head frame, for Subject::mouth_mesh()'s triangles. Surface() appends it to the skin.
  Eigen::Matrix3Xf mouth_positions;
};

struct SubjectOptions {
  std::filesystem::path scan_dir;  // the folder holding LeePerrySmith.glb and Map-COL.jpg
  std::filesystem::path landmark_annotation;  // iBUG .pts of the scan in the reference view
  int subdivisions = 2;   // midpoint subdivisions of the scan (wrinkle geometry needs ~1 mm edges)
  int texture_size = 1024;
  int identity = 0;  // 0: the scanned person; N > 0: another person of the shape model (identity.h)
  SkinType skin = kScanSkin;  // the scan's own complexion, or a Fitzpatrick type (skin_tone.h)
};

// The subject's files in `asset_dir`, a folder laid out like the project's assets/
// (face/leeperrysmith-head/ with the scan, its albedo and reference_landmarks.pts),
// or the shipped assets when it is empty (core/assets.h). Throws facecap::Error (file_not_found)
// when the shipped assets cannot be found; files missing from a given folder are reported when
// the subject loads them.
SubjectOptions subject_files(const std::filesystem::path& asset_dir);

class Subject {
 public:
  // Loads and prepares the scan (a second or two). Throws facecap::Error (file_not_found, malformed).
  explicit Subject(const SubjectOptions& options);

  // Every expression the subject can pull: the neutral, the eleven base faces, the fifteen visemes.
  static std::vector<std::string> expressions();
  // The face pulling `expression` (a canonical name), at `strength` (1 = the full expression).
  // Throws facecap::Error (usage) for a name the subject does not know.
  FaceState face(const std::string& expression, double strength = 1.0) const;

  // The face as a Surface in the rig frame.
  Surface surface(const FaceState& face, const Rigid3d& rig_from_head) const;

  // A point of `face` in the head frame.
  Eigen::Vector3d point(const FaceState& face, const SurfacePoint& p) const;
  Eigen::Vector2f uv(const SurfacePoint& p) const;
  // The landmarks of the rest mesh (a face's own are FaceState::landmarks).
  const std::vector<SurfacePoint>& landmarks() const { return landmarks_; }
  const blend::Mesh& rest_mesh() const { return rest_; }
  int identity() const { return identity_; }
  // The triangles one subdivision level up: their vertices are the first vertices of the fine
  // mesh (subdivision appends midpoints), so a face's positions index them directly. Ground-truth
  // surfaces are written at this level (~1.5 mm edges), a quarter of the fine mesh's size.
  const Eigen::Matrix3Xi& coarse_triangles() const { return coarse_triangles_; }
  // The mouth's inside at rest (FaceState::mouth_positions move it). In a Surface its vertices
  // and triangles follow the skin's (rest_mesh() sizes).
  const blend::Mesh& mouth_mesh() const { return mouth_; }

  // A smooth displacement centred on landmarks (defined in subject.cpp).
  struct Move;

 private:
  Eigen::Matrix3Xf displaced(const std::vector<Move>& moves, double jaw_deg, double strength) const;
  SurfacePoint cast(const cv::Point2d& reference_pixel) const;
  Eigen::Vector3f rest_landmark(int i) const;
  std::vector<float> jaw_weights() const;  // each rest vertex's share of the jaw's turn
  // The constructor's steps, in the order it takes them.
  void load_scan(const SubjectOptions& options);
  void see_reference_view();
  void fit_landmarks(const std::filesystem::path& annotation);
  void morph_identity();
  void load_albedo(const SubjectOptions& options);
  void build_mouth();
  struct FaceSteps;  // the steps of face() (subject.cpp)

  int identity_ = 0;
  blend::Mesh rest_;     // identity-morphed, subdivided, head frame
  Eigen::Matrix3Xi coarse_triangles_;
  cv::Mat albedo_;       // CV_32FC3 linear, identity tint applied
  SkinToneChange skin_tone_;  // the tone's change of the scan's complexion (none by default)
  std::vector<float> jaw_weight_;  // per rest vertex: 0 stays with the skull, 1 turns with the jaw
  blend::Mesh mouth_;              // the mouth's inside at rest (no normals)
  std::vector<float> mouth_jaw_weight_;
  std::vector<SurfacePoint> landmarks_;
  std::vector<cv::Point2d> landmark_pixels_;  // in the reference view
  cv::Mat reference_triangle_, reference_bary_;  // the reference view's G-buffer (for casting)
  std::vector<cv::Point2f> reference_vertex_pixels_;  // each rest vertex (before the identity morph) in the reference view
};

// The head pose of the standard sitting position: nose tip `distance_m` in front of the photo
// camera, face towards it.
Rigid3d default_head_pose(double distance_m);

}  // namespace facecap::sim
