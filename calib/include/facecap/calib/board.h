#pragma once
// Calibration boards: the board file of CONTRACT.md §3 and the board's geometry.
//
// Board frame: origin at the top-left outer corner of the printed pattern, x along squares_x
// (to the right on the print), y along squares_y (down on the print), z into the board, metres.

#include <filesystem>
#include <string>

namespace facecap::calib {

enum class BoardType { charuco_apriltag, charuco, chessboard, aprilgrid };

std::string_view to_string(BoardType type) noexcept;

struct BoardSpec {
  BoardType type = BoardType::charuco_apriltag;
  // charuco_apriltag, charuco, chessboard: squares across and down (inner corners are one fewer).
  int squares_x = 0;
  int squares_y = 0;
  double square_size = 0;  // metres
  double marker_size = 0;  // metres (charuco*, aprilgrid)
  std::string dictionary;  // "tag36h11" or an OpenCV aruco name such as DICT_6X6_250
  // aprilgrid
  int tag_cols = 0;
  int tag_rows = 0;
  double tag_size = 0;     // metres
  double tag_spacing = 0;  // gap between tags as a fraction of tag_size

  // Empty when the spec describes a board that can be made; otherwise what is wrong.
  std::string validate() const;
  // Printed size of the pattern, metres.
  double width_m() const;
  double height_m() const;
};

// Reads a board file. Throws facecap::Error: file_not_found, malformed (naming the key).
BoardSpec read_board_file(const std::filesystem::path& path);
BoardSpec parse_board(const std::string& yaml_text, const std::string& source_name);
std::string format_board(const BoardSpec& spec);

}  // namespace facecap::calib
