#include "facecap/capture/calibration_captures.h"

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "facecap/calib/captures.h"
#include "facecap/core/error.h"
#include "facecap/core/file_io.h"

namespace facecap::capture {
namespace fs = std::filesystem;

std::string calibration_pose_name(int index) {
  if (index < 0 || index > 999)
    throw Error(ErrorKind::usage, "calibration pose " + std::to_string(index), "pose indices are 0..999 (folders NNN)");
  char name[8];
  std::snprintf(name, sizeof name, "%03d", index);
  return name;
}

CalibrationCapturesWriter::CalibrationCapturesWriter(const fs::path& dir, const calib::BoardSpec& board) : dir_(dir) {
  const std::string board_text = calib::format_board(board);
  std::error_code ec;
  if (fs::exists(dir_ / "manifest.json", ec)) {
    const calib::Captures existing = calib::read_captures(dir_);
    if (read_file(existing.board_file, 1u << 20) != board_text)
      throw Error(ErrorKind::inconsistent, existing.board_file.string(),
                  "holds another board than the one being recorded; record into another folder");
    for (const calib::CapturePose& pose : existing.poses) poses_.push_back(pose.name);
    std::sort(poses_.begin(), poses_.end());
    return;
  }
  ensure_directory(dir_ / "poses");  // here, so that recorders on several threads need not race to make it
  write_file_atomic(dir_ / "board.yaml", board_text);
}

fs::path CalibrationCapturesWriter::pose_dir(const std::string& name) const { return dir_ / "poses" / name; }

bool CalibrationCapturesWriter::committed(const std::string& name) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return std::binary_search(poses_.begin(), poses_.end(), name);
}

void CalibrationCapturesWriter::require_uncommitted(const std::string& name) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  require_uncommitted_locked(name);
}

void CalibrationCapturesWriter::require_uncommitted_locked(const std::string& name) const {
  if (std::binary_search(poses_.begin(), poses_.end(), name))
    throw Error(ErrorKind::inconsistent, name, "is already a committed pose of " + dir_.string());
}

std::vector<std::string> CalibrationCapturesWriter::poses() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return poses_;
}

void CalibrationCapturesWriter::commit_pose(const std::string& name) {
  std::error_code ec;
  for (const fs::path& needed : {pose_dir(name) / "photo.png", pose_dir(name) / "range"})
    if (!fs::exists(needed, ec)) throw Error(ErrorKind::file_not_found, needed.string(), "pose " + name + " is not written");
  const std::lock_guard<std::mutex> lock(mutex_);
  require_uncommitted_locked(name);
  poses_.insert(std::lower_bound(poses_.begin(), poses_.end(), name), name);
  try {
    save();
  } catch (...) {
    poses_.erase(std::find(poses_.begin(), poses_.end(), name));
    throw;
  }
}

// Under mutex_: the manifest is written by one thread at a time, so the last one lists every pose.
void CalibrationCapturesWriter::save() const {
  const nlohmann::json manifest = {
      {"format", "facecap-calib-captures"}, {"version", 1}, {"board", "board.yaml"}, {"poses", poses_}};
  write_file_atomic(dir_ / "manifest.json", manifest.dump(2) + "\n");
}

}  // namespace facecap::capture
