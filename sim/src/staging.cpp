#include "facecap/sim/staging.h"

#include <algorithm>

#include "facecap/session/plan.h"
#include "facecap/core/file_io.h"
#include "facecap/sim/ground_truth.h"
#include "seeds.h"

namespace facecap::sim {

int default_take_index(const std::string& take) {
  static const std::vector<std::string> names = session::default_take_names();
  return int(std::find(names.begin(), names.end(), take) - names.begin());
}

void SessionStaging::before_attempt(const std::string& take, int, int attempt) {
  const std::uint64_t seed = rig_.options().seed, at = take_attempt_index(take, attempt);
  world_.restart_noise(SimSensor::photo, seed_for(seed, kTakePhoto, at));
  world_.restart_noise(SimSensor::range, seed_for(seed, kTakeScan, at));
}

void SessionStaging::before_photo(const std::string& take, int) {
  const Subject& s = rig_.subject();
  face_ = s.face(take);
  const int index = default_take_index(take);
  at_photo_ = rig_.head_pose(index, false);
  at_scan_ = rig_.head_pose(index, true);
  photo_surface_ = s.surface(face_, at_photo_);
  world_.stage(photo_surface_);
}

void SessionStaging::before_scan(const std::string&, int) {
  scan_surface_ = rig_.subject().surface(face_, at_scan_);
  world_.stage(scan_surface_);
}

void SessionStaging::after_commit(const std::string& take, int, const std::filesystem::path&) {
  write_take_truth(rig_, face_, at_photo_, at_scan_, photo_surface_, scan_surface_, truth_ / "takes" / take);
}

void BoardStaging::before_photo(const std::string&, int index) {
  const auto i = static_cast<std::size_t>(index);
  // A real board bends a little when held by its edge: up to a millimetre at the centre.
  const double flex = 0.0005 * double((i * 37) % 3);
  world_.stage(rig_.board_surface(poses_.at(i), flex));
  // Pose i's photo is frame i of the board photos' stream; its scan is a stream of its own,
  // frame k under pattern k.
  world_.restart_noise(SimSensor::photo, mix_seed(seed_, kBoardPhoto), i);
  world_.restart_noise(SimSensor::range, seed_for(seed_, kBoardScan, i));
}

void BoardStaging::after_commit(const std::string& pose, int index, const std::filesystem::path&) {
  write_file_atomic(truth_ / "poses" / pose / "board_pose.yaml", format_board_pose(poses_.at(std::size_t(index))));
}

}  // namespace facecap::sim
