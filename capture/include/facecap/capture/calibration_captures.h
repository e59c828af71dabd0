#pragma once
// Calibration captures on disk as a rig records them (docs/formats.md "Calibration captures"),
// the folder calib's read_captures() reads:
//
//   DIR/board.yaml              the board held in front of the rig
//   DIR/poses/NNN/photo.png     the still camera's view of pose NNN
//   DIR/poses/NNN/range/        the range finder's raw scan folder of it
//   DIR/manifest.json           format facecap-calib-captures, version 1, board, the committed poses
//
// A pose is committed when its name is in manifest.json, which is rewritten atomically after each
// pose, so an interrupted recording holds whole poses only and a writer resumes after them.
// Threads: commit_pose() and the queries may be called from several threads at once, so that
// recorders on their own devices commit poses side by side into one folder.

#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include "facecap/calib/board.h"

namespace facecap::capture {

// The folder name of pose `index` ("000" .. "999"). Throws facecap::Error (usage) outside that.
std::string calibration_pose_name(int index);

class CalibrationCapturesWriter {
 public:
  // Creates `dir` and DIR/poses and writes board.yaml; with an existing manifest.json it resumes, keeping the
  // poses listed there. Throws facecap::Error: io, inconsistent (the folder's board is another
  // one), and read_captures' kinds for a damaged manifest or a listed pose's missing files.
  CalibrationCapturesWriter(const std::filesystem::path& dir, const calib::BoardSpec& board);

  const std::filesystem::path& dir() const { return dir_; }
  // DIR/poses/NAME, where a recorder writes the pose before committing it (not created here).
  std::filesystem::path pose_dir(const std::string& name) const;
  bool committed(const std::string& name) const;
  // Throws facecap::Error (inconsistent) when pose `name` is committed already.
  void require_uncommitted(const std::string& name) const;
  // The committed poses, sorted by name.
  std::vector<std::string> poses() const;

  // Lists pose `name`, whose photo.png and range/ are written under pose_dir(name), in
  // manifest.json. Throws facecap::Error: inconsistent (already committed), file_not_found (its
  // files), io.
  void commit_pose(const std::string& name);

 private:
  void require_uncommitted_locked(const std::string& name) const;
  void save() const;

  std::filesystem::path dir_;
  mutable std::mutex mutex_;
  std::vector<std::string> poses_;  // sorted
};

}  // namespace facecap::capture
