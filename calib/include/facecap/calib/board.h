#pragma once
// Calibration boards: the board file (docs/formats.md) and the board's geometry.
//
// Board frame: origin at the top-left outer corner of the printed pattern, x along squares_x
// (to the right on the print), y along squares_y (down on the print), z into the board, metres.

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <string>
#include <vector>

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

// ---- Geometry -------------------------------------------------------------------------------
// Checker boards (charuco_apriltag, charuco, chessboard): square (0, 0) at the top-left is black,
// square (i, j) is black when (i + j) is even, as OpenCV's CharucoBoard lays it out. Markers sit
// centred in the white squares, numbered 0, 1, ... row by row (top row first, left to right).
// The detectable corners are the inner checker corners: corner (i, j) (i < squares_x - 1,
// j < squares_y - 1) has id j * (squares_x - 1) + i and lies at ((i + 1) s, (j + 1) s, 0).
// aprilgrid: tag (c, r) has id r * tag_cols + c (top row first) and its top-left corner at
// (c (1 + spacing) t, r (1 + spacing) t, 0); its four corners are the detectable corners, with
// id 4 * tag_id + k for k = 0..3 in the order of BoardTag::corners.

struct BoardPoint {
  int id = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // board frame, metres
};

// One marker (tag36h11 tag or aruco marker) on the board. corners[k] follow libapriltag's and
// aruco's order as seen on the print: top-left, top-right, bottom-right, bottom-left.
struct BoardTag {
  int id = 0;
  std::array<Eigen::Vector3d, 4> corners;
};

// Every detectable corner, sorted by id.
std::vector<BoardPoint> board_corners(const BoardSpec& spec);
// Every marker, sorted by id (empty for a chessboard).
std::vector<BoardTag> board_tags(const BoardSpec& spec);
// Number of the marker's cells across, black border included (8 for tag36h11, markerSize+2 for
// an aruco dictionary), and the cells themselves row by row, true = black.
int marker_cells_across(const BoardSpec& spec);
std::vector<bool> marker_cells(const BoardSpec& spec, int tag_id);

// An axis-aligned black rectangle of the print, board frame, metres: [x0, x1) x [y0, y1).
struct BoardRect {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};
// The print as black rectangles on white (none overlap). Rendering to pixels, SVG and PDF all
// draw this one list, so every output shows the same geometry.
std::vector<BoardRect> board_black_rects(const BoardSpec& spec);

}  // namespace facecap::calib
