#include <iterator>
#include <opencv2/core.hpp>
#include <sstream>

#include "facecap/calib/board.h"
#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "facecap/core/yaml_file.h"
#include "internal/aruco_dictionary.h"

namespace facecap::calib {
namespace {

constexpr std::uintmax_t kMaxBoardFileBytes = 1u << 20;

const char* const kArucoNames[] = {"DICT_4X4_50",   "DICT_4X4_100",  "DICT_4X4_250",  "DICT_4X4_1000", "DICT_5X5_50",
                                 "DICT_5X5_100",  "DICT_5X5_250",  "DICT_5X5_1000", "DICT_6X6_50",   "DICT_6X6_100",
                                 "DICT_6X6_250",  "DICT_6X6_1000", "DICT_7X7_50",   "DICT_7X7_100",  "DICT_7X7_250",
                                 "DICT_7X7_1000", "DICT_ARUCO_ORIGINAL", "DICT_APRILTAG_16h5", "DICT_APRILTAG_25h9",
                                 "DICT_APRILTAG_36h10", "DICT_APRILTAG_36h11"};
// Codes per dictionary, in the order above (OpenCV's PREDEFINED_DICTIONARY_NAME order).
const int kArucoSizes[] = {50, 100, 250, 1000, 50, 100, 250, 1000, 50, 100, 250, 1000,
                           50, 100, 250, 1000, 1024, 30, 35, 2320, 587};

int aruco_index(const std::string& name) {
  for (int i = 0; i < static_cast<int>(std::size(kArucoNames)); ++i)
    if (name == kArucoNames[i]) return i;
  return -1;
}

bool is_aruco_dictionary(const std::string& name) { return aruco_index(name) >= 0; }

int markers_on(const BoardSpec& spec) {
  if (spec.type == BoardType::aprilgrid) return spec.tag_cols * spec.tag_rows;
  if (spec.type == BoardType::chessboard) return 0;
  return spec.squares_x * spec.squares_y / 2;  // white squares: (i + j) odd
}

}  // namespace

namespace detail {

cv::Ptr<cv::aruco::Dictionary> aruco_dictionary(const std::string& name) {
  const int index = aruco_index(name);
  if (index < 0) throw Error(ErrorKind::malformed, "dictionary", "'" + name + "' is not an OpenCV aruco dictionary");
  return cv::aruco::getPredefinedDictionary(index);
}

int dictionary_size(const std::string& name) {
  if (name == "tag36h11") return 587;
  const int index = aruco_index(name);
  return index < 0 ? 0 : kArucoSizes[index];
}

}  // namespace detail

std::string_view to_string(BoardType type) noexcept {
  switch (type) {
    case BoardType::charuco_apriltag: return "charuco_apriltag";
    case BoardType::charuco: return "charuco";
    case BoardType::chessboard: return "chessboard";
    case BoardType::aprilgrid: return "aprilgrid";
  }
  return "charuco_apriltag";
}

std::string BoardSpec::validate() const {
  std::ostringstream why;
  if (type == BoardType::aprilgrid) {
    if (tag_cols < 1 || tag_rows < 1 || tag_cols * tag_rows < 4) why << "aprilgrid needs at least 4 tags (tag_cols x tag_rows)";
    else if (!(tag_size > 0)) why << "tag_size must be positive (metres)";
    else if (!(tag_spacing > 0) || tag_spacing > 2) why << "tag_spacing (gap / tag_size) must be in (0, 2]";
    else if (dictionary != "tag36h11") why << "aprilgrid uses dictionary tag36h11";
    else if (markers_on(*this) > detail::dictionary_size(dictionary))
      why << "aprilgrid needs " << markers_on(*this) << " tags but tag36h11 has only 587";
    return why.str();
  }
  if (squares_x < 3 || squares_y < 3) {
    why << "squares_x and squares_y must be at least 3 (got " << squares_x << "x" << squares_y << ")";
  } else if (!(square_size > 0) || square_size > 1) {
    why << "square_size must be in metres, between 0 and 1 (got " << square_size << ")";
  } else if (type != BoardType::chessboard) {
    if (!(marker_size > 0) || marker_size >= square_size) {
      why << "marker_size must be positive and smaller than square_size";
    } else if (type == BoardType::charuco_apriltag && dictionary != "tag36h11") {
      why << "charuco_apriltag uses dictionary tag36h11 (got '" << dictionary << "')";
    } else if (type == BoardType::charuco && !is_aruco_dictionary(dictionary)) {
      why << "dictionary '" << dictionary << "' is not an OpenCV aruco dictionary such as DICT_6X6_250";
    } else if (markers_on(*this) > detail::dictionary_size(dictionary)) {
      why << "the board needs " << markers_on(*this) << " markers but dictionary " << dictionary << " has only "
          << detail::dictionary_size(dictionary);
    }
  }
  return why.str();
}

double BoardSpec::width_m() const {
  if (type == BoardType::aprilgrid) return tag_cols * tag_size + (tag_cols - 1) * tag_spacing * tag_size;
  return squares_x * square_size;
}

double BoardSpec::height_m() const {
  if (type == BoardType::aprilgrid) return tag_rows * tag_size + (tag_rows - 1) * tag_spacing * tag_size;
  return squares_y * square_size;
}

BoardSpec parse_board(const std::string& yaml_text, const std::string& source_name) {
  auto fail = [&](const std::string& problem) -> void { throw Error(ErrorKind::malformed, source_name, problem); };
  cv::FileStorage fs = open_yaml(yaml_text, source_name);
  const cv::FileNode root = fs.root();
  auto number = [&](const char* key, bool integer) -> double {
    const cv::FileNode n = root[key];
    if (n.empty() || n.isNone()) fail(std::string("missing key '") + key + "'");
    if (integer ? !n.isInt() : !(n.isInt() || n.isReal())) {
      fail(std::string("'") + key + "' must be " + (integer ? "a whole number" : "a number"));
    }
    return static_cast<double>(n);
  };
  const cv::FileNode type_node = root["type"];
  if (type_node.empty() || !type_node.isString()) fail("missing key 'type'");
  const std::string type = static_cast<std::string>(type_node);
  BoardSpec spec;
  if (type == "charuco_apriltag") spec.type = BoardType::charuco_apriltag;
  else if (type == "charuco") spec.type = BoardType::charuco;
  else if (type == "chessboard") spec.type = BoardType::chessboard;
  else if (type == "aprilgrid") spec.type = BoardType::aprilgrid;
  else fail("board type '" + type + "' is not one of charuco_apriltag, charuco, chessboard, aprilgrid");

  const cv::FileNode dict = root["dictionary"];
  if (!dict.empty() && dict.isString()) spec.dictionary = static_cast<std::string>(dict);
  if (spec.type == BoardType::aprilgrid) {
    spec.tag_cols = static_cast<int>(number("tag_cols", true));
    spec.tag_rows = static_cast<int>(number("tag_rows", true));
    spec.tag_size = number("tag_size", false);
    spec.tag_spacing = number("tag_spacing", false);
    if (spec.dictionary.empty()) spec.dictionary = "tag36h11";
  } else {
    spec.squares_x = static_cast<int>(number("squares_x", true));
    spec.squares_y = static_cast<int>(number("squares_y", true));
    spec.square_size = number("square_size", false);
    if (spec.type != BoardType::chessboard) {
      spec.marker_size = number("marker_size", false);
      if (spec.dictionary.empty()) fail("missing key 'dictionary'");
    }
  }
  if (const std::string why = spec.validate(); !why.empty()) fail(why);
  return spec;
}

BoardSpec read_board_file(const std::filesystem::path& path) {
  return parse_board(read_file(path, kMaxBoardFileBytes), path.string());
}

std::string format_board(const BoardSpec& spec) {
  cv::FileStorage fs(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  fs << "type" << std::string(to_string(spec.type));
  if (spec.type == BoardType::aprilgrid) {
    fs << "tag_cols" << spec.tag_cols << "tag_rows" << spec.tag_rows << "tag_size" << spec.tag_size
       << "tag_spacing" << spec.tag_spacing;
  } else {
    fs << "squares_x" << spec.squares_x << "squares_y" << spec.squares_y << "square_size" << spec.square_size;
    if (spec.type != BoardType::chessboard) fs << "marker_size" << spec.marker_size;
  }
  if (!spec.dictionary.empty()) fs << "dictionary" << spec.dictionary;
  return fs.releaseAndGetString();
}

}  // namespace facecap::calib
