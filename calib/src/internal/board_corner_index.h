#pragma once
// Which detected corners a solver can use: those whose id names a corner of the board, with where
// that corner is on the board (private to calib/).
#include <Eigen/Core>
#include <map>
#include <vector>

#include "facecap/calib/board.h"
#include "facecap/calib/board_detector.h"

namespace facecap::calib::detail {

// One board corner seen in one image: its id, where it is on the board, where in the image.
struct SeenCorner {
  int id = 0;
  Eigen::Vector3d board = Eigen::Vector3d::Zero();  // board frame, metres
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
};

// The board's corners by id.
class BoardCornerIndex {
 public:
  explicit BoardCornerIndex(const BoardSpec& board) {
    for (const BoardPoint& p : board_corners(board)) position_[p.id] = p.position;
  }

  // The corners of `observation` that are on this board, in its order (an id the board does not
  // have, from a detector that misread a tag, is passed over).
  std::vector<SeenCorner> seen_in(const BoardObservation& observation) const {
    std::vector<SeenCorner> seen;
    for (size_t i = 0; i < observation.size(); ++i)
      if (const Eigen::Vector3d* board = find(observation.ids[i])) seen.push_back({observation.ids[i], *board, observation.pixels[i]});
    return seen;
  }

  // Where corner `id` is on the board, or null when the board has none of that id.
  const Eigen::Vector3d* find(int id) const {
    const auto it = position_.find(id);
    return it == position_.end() ? nullptr : &it->second;
  }

 private:
  std::map<int, Eigen::Vector3d> position_;
};

}  // namespace facecap::calib::detail
