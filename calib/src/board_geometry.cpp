// Board geometry: the corners, markers and black rectangles of each board type (board.h says
// the layout). Marker bit patterns come from the libraries that detect them (libapriltag's
// apriltag_to_image, OpenCV aruco's dictionaries), so a print can only show codes they can read.
#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

#include <cstdlib>
#include <memory>
#include <opencv2/aruco.hpp>

#include "facecap/calib/board.h"
#include "facecap/core/error.h"
#include "internal/aruco_dictionary.h"

namespace facecap::calib {
namespace {

bool is_checker(const BoardSpec& spec) { return spec.type != BoardType::aprilgrid; }
bool has_markers(const BoardSpec& spec) { return spec.type != BoardType::chessboard; }

// Top-left corner of white square number `index` (row-major over the white squares).
std::vector<std::pair<int, int>> white_squares(const BoardSpec& spec) {
  std::vector<std::pair<int, int>> out;
  for (int j = 0; j < spec.squares_y; ++j)
    for (int i = 0; i < spec.squares_x; ++i)
      if ((i + j) % 2 == 1) out.emplace_back(i, j);
  return out;
}

// Top-left corner of each marker, board frame, and the marker's side.
std::vector<Eigen::Vector2d> marker_origins(const BoardSpec& spec, double* side) {
  std::vector<Eigen::Vector2d> out;
  if (spec.type == BoardType::aprilgrid) {
    *side = spec.tag_size;
    const double pitch = spec.tag_size * (1 + spec.tag_spacing);
    for (int r = 0; r < spec.tag_rows; ++r)
      for (int c = 0; c < spec.tag_cols; ++c) out.emplace_back(c * pitch, r * pitch);
    return out;
  }
  *side = spec.marker_size;
  const double inset = (spec.square_size - spec.marker_size) / 2;
  for (const auto& [i, j] : white_squares(spec))
    out.emplace_back(i * spec.square_size + inset, j * spec.square_size + inset);
  return out;
}

struct ApriltagFamily {
  apriltag_family_t* family = tag36h11_create();
  ~ApriltagFamily() { tag36h11_destroy(family); }
};

}  // namespace

std::vector<BoardPoint> board_corners(const BoardSpec& spec) {
  std::vector<BoardPoint> out;
  if (is_checker(spec)) {
    for (int j = 0; j + 1 < spec.squares_y; ++j)
      for (int i = 0; i + 1 < spec.squares_x; ++i)
        out.push_back({j * (spec.squares_x - 1) + i,
                       Eigen::Vector3d((i + 1) * spec.square_size, (j + 1) * spec.square_size, 0)});
    return out;
  }
  for (const BoardTag& tag : board_tags(spec))
    for (int k = 0; k < 4; ++k) out.push_back({4 * tag.id + k, tag.corners[k]});
  return out;
}

std::vector<BoardTag> board_tags(const BoardSpec& spec) {
  std::vector<BoardTag> out;
  if (!has_markers(spec)) return out;
  double side = 0;
  const std::vector<Eigen::Vector2d> origins = marker_origins(spec, &side);
  for (size_t n = 0; n < origins.size(); ++n) {
    const Eigen::Vector2d& o = origins[n];
    BoardTag tag;
    tag.id = static_cast<int>(n);
    tag.corners = {Eigen::Vector3d(o.x(), o.y(), 0), Eigen::Vector3d(o.x() + side, o.y(), 0),
                   Eigen::Vector3d(o.x() + side, o.y() + side, 0), Eigen::Vector3d(o.x(), o.y() + side, 0)};
    out.push_back(tag);
  }
  return out;
}

int marker_cells_across(const BoardSpec& spec) {
  if (spec.dictionary == "tag36h11") return 8;  // 6x6 data bits inside a one-cell black border
  return detail::aruco_dictionary(spec.dictionary)->markerSize + 2;
}

std::vector<bool> marker_cells(const BoardSpec& spec, int tag_id) {
  const int n = marker_cells_across(spec);
  std::vector<bool> cells(static_cast<size_t>(n * n), true);
  if (spec.dictionary == "tag36h11") {
    static const ApriltagFamily tags;
    if (tag_id < 0 || tag_id >= static_cast<int>(tags.family->ncodes))
      throw Error(ErrorKind::malformed, "board", "tag36h11 has no tag " + std::to_string(tag_id));
    // apriltag_to_image draws the tag with its outer white ring: total_width = 10 cells.
    image_u8_t* im = apriltag_to_image(tags.family, tag_id);
    const int ring = (im->width - n) / 2;
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) cells[static_cast<size_t>(y * n + x)] = im->buf[(y + ring) * im->stride + x + ring] < 128;
    // libapriltag 3.3 (Debian) does not export image_u8_destroy; it is free() of the buffer and
    // the struct, which image_u8_create allocated with calloc.
    free(im->buf);
    free(im);
    return cells;
  }
  const cv::Ptr<cv::aruco::Dictionary> dict = detail::aruco_dictionary(spec.dictionary);
  if (tag_id < 0 || tag_id >= dict->bytesList.rows)
    throw Error(ErrorKind::malformed, "board", spec.dictionary + " has no marker " + std::to_string(tag_id));
  const cv::Mat bits = cv::aruco::Dictionary::getBitsFromByteList(dict->bytesList.rowRange(tag_id, tag_id + 1),
                                                                  dict->markerSize);
  for (int y = 0; y < dict->markerSize; ++y)
    for (int x = 0; x < dict->markerSize; ++x)
      cells[static_cast<size_t>((y + 1) * n + x + 1)] = bits.at<unsigned char>(y, x) == 0;
  return cells;
}

std::vector<BoardRect> board_black_rects(const BoardSpec& spec) {
  std::vector<BoardRect> out;
  if (is_checker(spec)) {
    for (int j = 0; j < spec.squares_y; ++j)
      for (int i = 0; i < spec.squares_x; ++i)
        if ((i + j) % 2 == 0)
          out.push_back({i * spec.square_size, j * spec.square_size, (i + 1) * spec.square_size,
                         (j + 1) * spec.square_size});
  }
  if (!has_markers(spec)) return out;
  const int n = marker_cells_across(spec);
  for (const BoardTag& tag : board_tags(spec)) {
    const std::vector<bool> cells = marker_cells(spec, tag.id);
    const double x0 = tag.corners[0].x(), y0 = tag.corners[0].y();
    const double cell = (tag.corners[1].x() - x0) / n;
    // Runs of black cells along a row become one rectangle: fewer seams in vector viewers.
    for (int y = 0; y < n; ++y) {
      for (int x = 0; x < n;) {
        if (!cells[static_cast<size_t>(y * n + x)]) {
          ++x;
          continue;
        }
        int end = x;
        while (end < n && cells[static_cast<size_t>(y * n + end)]) ++end;
        out.push_back({x0 + x * cell, y0 + y * cell, x0 + end * cell, y0 + (y + 1) * cell});
        x = end;
      }
    }
  }
  return out;
}

}  // namespace facecap::calib
