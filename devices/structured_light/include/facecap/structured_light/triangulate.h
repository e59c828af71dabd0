#pragma once
// Triangulation of decoded projector coordinates into an organised range scan.
//
// The range camera and the projector come from a rig file (devices `range_camera` and
// `range_projector`, core/rig.h); the projector is an inverse camera with the same lens model. For
// each decoded camera pixel the 3D point lies on the camera's (undistorted) viewing ray; its depth t
// along the ray is found where the point projects, through the projector's lens model, onto
//   ray_plane: the decoded projector column (Newton on one residual; the column's "plane" is curved
//              by the projector's distortion, and this follows it exactly), or
//   ray_ray:   the decoded column and row together, least squares in projector pixels (Gauss-Newton
//              on two residuals; starts from the midpoint of the camera and projector rays).
// Either way a point whose reprojected row disagrees with the decoded row by more than
// max_row_disagreement_px is rejected (column and row do not belong to one projector ray: a decoding
// error or an interreflection). Normals come from the organised neighbours (central differences).
//
// Frames: `xyz` and `normal` are in the rig frame; `depth` is z in the range camera's frame.
// Threads: triangulate() splits rows over OpenCV's thread pool; it is safe to call concurrently.

#include <opencv2/core.hpp>
#include <string>

#include "facecap/core/camera_model.h"
#include "facecap/core/rig.h"
#include "facecap/core/rigid3.h"
#include "facecap/structured_light/decode.h"

namespace facecap::structured_light {

struct RangeGeometry {
  CameraModel camera;
  CameraModel projector;
  Rigid3d rig_from_camera;
  Rigid3d rig_from_projector;
  // From a rig's `range_camera` and `range_projector`. Throws facecap::Error (inconsistent) naming
  // what is missing.
  static RangeGeometry from_rig(const Rig& rig);
};

enum class TriangulationMethod { automatic, ray_plane, ray_ray };  // automatic: ray_ray when rows are decoded

struct TriangulationOptions {
  TriangulationMethod method = TriangulationMethod::automatic;
  double max_row_disagreement_px = 1.5;  // projector px; Gray code alone is good to +-0.5 px per axis
  double min_depth_m = 0.05;
  double max_depth_m = 20.0;
  // Neighbours further apart than this fraction of the depth are a surface break: no normal across.
  double max_neighbour_gap = 0.02;
  // Fringe compression (phase only): a point is rejected where the decoded column (row) moves by more
  // than this many projector px per camera px, measured over +-fringe_span_baseline_px camera px.
  // Past a quarter of the phase period per camera pixel the phase is washed out (and pixels mixing
  // both sides of an occlusion carry a neighbour's code); facecap scan sets period / 4. 0: off (the
  // default here, since triangulation does not know the period; Gray code alone has no fringe).
  double max_column_span_px = 0;
  double max_row_span_px = 0;
  // 4 px: the wrong bands beside occlusions are self-consistent over 1..3 px (on the virtual face,
  // +-1 px removes a tenth of what +-4 does; +-5 costs more coverage for little).
  int fringe_span_baseline_px = 4;
  // Surface support (after the fringe test): a point is rejected unless this fraction of its
  // (2 support_radius_px + 1)^2 neighbourhood (inside the image) holds points whose depth differs by
  // less than max_support_depth_gap_m per camera px of separation. facecap scan uses 7x7, half,
  // 2 mm/px: on the virtual face this removes the carried-code fragments and flyers beside
  // occlusions (0.47 -> 0.34 mm RMS) for 0.3 % of coverage; a straight silhouette keeps ~4/7 of its
  // window. Stricter (0.55) reaches ~0.30 mm but leaves coverage at the 97 % goal's edge. 0 (the
  // library default): off, so triangulation alone stays exact on steep, coarsely sampled surfaces.
  double min_support_fraction = 0;
  int support_radius_px = 3;
  double max_support_depth_gap_m = 0.002;  // per camera px of separation: steep surfaces keep their support
  bool IsValid(std::string* error) const;
};

struct TriangulationSummary {
  long decoded = 0, triangulated = 0;
  long rejected_disagreement = 0, rejected_depth = 0, no_solution = 0;
  long rejected_fringe_span = 0;  // triangulated, then rejected by the fringe-compression test
  long rejected_unsupported = 0;  // triangulated, then rejected by the surface-support test
  TriangulationMethod method = TriangulationMethod::ray_plane;
  double rms_row_disagreement_px = 0;  // over triangulated points (0 for ray_plane without rows)
  double seconds = 0;
  std::string FullReport() const;
};

// An organised range scan: one entry per range-camera pixel, NaN where there is no point.
struct RangeScan {
  cv::Mat xyz;         // CV_32FC3, rig frame, metres
  cv::Mat depth;       // CV_32FC1, z in the range camera's frame, metres
  cv::Mat intensity;   // CV_32FC1, the white frame (8-bit grey levels)
  cv::Mat confidence;  // CV_32FC1 in [0, 1] (the decoder's), 0 where there is no point
  cv::Mat normal;      // CV_32FC3, rig frame, unit, facing the camera; NaN where unknown
  TriangulationSummary summary;

  long point_count() const;
};

// Throws facecap::Error: usage (options), inconsistent (decoded maps not of the camera's size or the
// projector's size different from the decoded sequence's).
RangeScan triangulate(const Decoded& decoded, const RangeGeometry& geometry, const TriangulationOptions& options = {});

// Writes the scan's points (those with a normal; NaN-free) as binary little-endian PLY: x y z,
// intensity, nx ny nz (Open3D, MeshLab) and normal_x normal_y normal_z (PCL's field names), all
// float32, rig frame, metres; written atomically. Returns the number of points written. Throws
// facecap::Error (io).
long write_ply(const RangeScan& scan, const std::filesystem::path& path);

// depth.tiff (32-bit float, metres, NaN where none). Throws facecap::Error (io).
void write_depth(const RangeScan& scan, const std::filesystem::path& path);

}  // namespace facecap::structured_light
