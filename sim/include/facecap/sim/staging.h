#pragma once
// What stands in front of the virtual rig for each capture: the recorders' hooks
// (capture/photo_and_scan.h) stage the scene before the photo and the scan and write its ground
// truth once the capture is committed (ground_truth.h). `facecap sim session` and `facecap sim
// calib` record through them, and so does `facecap capture` on sim://rig.

#include <filesystem>
#include <string>
#include <vector>

#include "facecap/capture/photo_and_scan.h"
#include "facecap/sim/subject.h"
#include "facecap/sim/virtual_rig.h"
#include "facecap/sim/world.h"

namespace facecap::sim {

// A take's place in the default take list (its head pose is drawn by it), or the list's size for
// a name outside it.
int default_take_index(const std::string& take);

// A session's takes: each take's face staged at the photo's and the scan's instants (the head
// sways in between, as a person's does).
class SessionStaging final : public capture::CaptureHooks {
 public:
  // Nothing is owned: `rig` and `world` must outlive the staging. `truth`: SESSION/ground_truth.
  SessionStaging(VirtualRig& rig, SimWorld& world, std::filesystem::path truth)
      : rig_(rig), world_(world), truth_(std::move(truth)) {}

  // Each attempt's noise is drawn from (seed, take, attempt), whatever the cameras delivered
  // before (a live preview between takes, another take's retakes), so a take's files depend on
  // nothing but the take and its attempt.
  void before_attempt(const std::string& take, int index, int attempt) override;
  // The pose is drawn by the take's place in the default list, not in the session's plan, so that
  // a session of a few takes poses each as a whole session does.
  void before_photo(const std::string& take, int index) override;
  void before_scan(const std::string& take, int index) override;
  void after_commit(const std::string& take, int index, const std::filesystem::path& dir) override;

 private:
  VirtualRig& rig_;
  SimWorld& world_;
  std::filesystem::path truth_;
  FaceState face_;
  Rigid3d at_photo_, at_scan_;
  Surface photo_surface_, scan_surface_;  // what the cameras saw, kept for the ground truth
};

// Calibration poses: the board staged before the photo (held still for the scan), with the pose's
// own noise streams, so that poses recorded side by side on their own worlds draw the noise they
// would in any order; once the pose is committed its true pose is written into `truth`/poses/.
class BoardStaging final : public capture::CaptureHooks {
 public:
  // Nothing is owned: `rig`, `world` and `poses` must outlive the staging.
  BoardStaging(VirtualRig& rig, SimWorld& world, const std::vector<Rigid3d>& poses, std::uint64_t seed,
               std::filesystem::path truth)
      : rig_(rig), world_(world), poses_(poses), seed_(seed), truth_(std::move(truth)) {}

  void before_photo(const std::string& pose, int index) override;
  void after_commit(const std::string& pose, int index, const std::filesystem::path& dir) override;

 private:
  VirtualRig& rig_;
  SimWorld& world_;
  const std::vector<Rigid3d>& poses_;
  std::uint64_t seed_;
  std::filesystem::path truth_;
};

// The range camera's exposure for the board, relative to the face's: the projector's white on
// white paper (0.85) would clip where skin (~0.45) does not, and clipped white squares moved the
// range camera's corners by ~0.1 px on the near poses, which tilted the solved range camera by
// 0.1 deg. An operator lowers the exposure for the board until its white frame does not clip;
// this keeps the nearest pose's white paper at ~0.9 of full scale.
constexpr double kBoardScanExposure = 0.45;

}  // namespace facecap::sim
