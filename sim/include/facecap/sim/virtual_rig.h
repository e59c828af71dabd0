#pragma once
// The virtual rig as a whole: the true rig, its lenses, the projector's pattern sequence, the
// subject and the boards, and how its cameras render them. What it records is in recordings.h, its
// ground truth in ground_truth.h, its devices in world.h.
//
// Everything is a pure function of SimOptions (seed included): the same options give
// byte-identical images. Threads: one VirtualRig is used from one thread; rendering inside it runs
// on OpenCV's thread pool.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "facecap/calib/board.h"
#include "facecap/core/rig.h"
#include "facecap/sim/rig_model.h"
#include "facecap/sim/scene.h"
#include "facecap/sim/subject.h"
#include "facecap/structured_light/sequence.h"

namespace facecap::sim {

struct SimOptions {
  std::uint64_t seed = 1;
  SimRigOptions rig;
  PhotoOptions photo;
  ScanOptions scan;
  // The subject's head scan and landmark template: a folder laid out like the shipped assets
  // (subject_files() in subject.h); empty for the shipped assets themselves.
  std::filesystem::path asset_dir;
  int identity = 0;                   // the subject's identity (identity.h): 0 is the scanned person
  double head_motion = 1.0;           // scale of the subject's sway between and within takes
  SkinType skin = kScanSkin;          // the subject's skin tone (skin_tone.h)
  int calibration_poses = 12;
  calib::BoardSpec board;             // defaults to a 9x7 charuco_apriltag, 30 mm squares
  // The range finder's sequence: OpenCV's Gray-code layout with white and black (42 frames at
  // 1024x768), then, when phase_steps > 0, N-step phase shifting along columns (and rows when
  // phase_rows) at phase_period projector pixels, for sub-pixel depth.
  int phase_steps = 0;
  int phase_period = 16;
  bool phase_rows = true;
  // A fault to test against: the range camera goes away (ErrorKind::disconnected, as a camera
  // whose cable is pulled) after delivering this many frames since it was opened; 0: never.
  std::uint64_t range_disconnect_after = 0;

  SimOptions();
  bool IsValid(std::string* error) const;
  // Sensor noise on or off for both cameras.
  void set_noise(bool on);
};


class VirtualRig {
 public:
  explicit VirtualRig(const SimOptions& options);
  ~VirtualRig();
  const Rig& rig() const { return rig_; }
  const SimOptions& options() const { return options_; }
  const structured_light::PatternSequence& sequence() const { return sequence_; }
  // Loaded on first use (about a second).
  const Subject& subject();

  // The still camera's photo of a surface.
  cv::Mat photo(const Surface& surface, std::uint64_t seed);
  // The range camera's frames of the whole pattern sequence on a surface holding still, and the
  // true depth map. `exposure` scales the range camera's exposure (1: the face's).
  std::vector<cv::Mat> scan(const Surface& surface, std::uint64_t seed, cv::Mat* true_depth, double exposure = 1.0);

  // The range finder's view of a surface, for rendering single frames on demand (the backend).
  ProjectedScan projected_scan(const Surface& surface, double exposure = 1.0) const;
  const LensView& photo_view() const { return photo_view_; }
  // Which of `points` (on `surface`) the camera `device` ("photo" or "range_camera") sees: in
  // its image, on the side of the skin that faces it, and not hidden by other parts of the
  // surface (the nose, a cheek, the far side of the head).
  std::vector<bool> sees(const std::string& device, const Surface& surface, const std::vector<SurfacePoint>& points) const;

  // A matte grey card, 0.5 x 0.4 m, facing the rig at the subject distance (slightly turned).
  Surface plane_surface() const;
  // The board printed at true scale on a plane (`flex_m`: bow at its centre), at rig_from_board.
  Surface board_surface(const Rigid3d& rig_from_board, double flex_m) const;
  // The poses a careful operator would hold the board in: covering both views, tilted up to ~30
  // degrees, near and far.
  std::vector<Rigid3d> board_poses() const;
  // The subject's head pose for take `index` (photo instant) and the small sway by the scan.
  Rigid3d head_pose(int take_index, bool at_scan) const;

 private:
  SimOptions options_;
  Rig rig_;
  LensView photo_view_, range_view_;
  structured_light::PatternSequence sequence_;
  std::vector<cv::Mat> patterns_;
  std::unique_ptr<Subject> subject_;
  mutable cv::Mat board_texture_;  // rendered on first use
  double board_ppm_ = 0;
  int board_margin_px_ = 0;
};

}  // namespace facecap::sim
