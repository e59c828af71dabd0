#include <gtest/gtest.h>

#include "facecap/calib/board.h"
#include "facecap/core/error.h"

namespace facecap::calib {
namespace {

TEST(BoardFile, ReadsTheContractExample) {
  const BoardSpec spec = parse_board(R"(%YAML:1.0
---
type: charuco_apriltag     # charuco_apriltag | charuco | chessboard | aprilgrid
squares_x: 9
squares_y: 7
square_size: 0.03          # metres
marker_size: 0.022         # metres
dictionary: tag36h11
)", "board.yaml");
  EXPECT_EQ(spec.type, BoardType::charuco_apriltag);
  EXPECT_EQ(spec.squares_x, 9);
  EXPECT_EQ(spec.squares_y, 7);
  EXPECT_DOUBLE_EQ(spec.square_size, 0.03);
  EXPECT_DOUBLE_EQ(spec.marker_size, 0.022);
  EXPECT_DOUBLE_EQ(spec.width_m(), 0.27);
}

TEST(BoardFile, ReadsEveryTypeAndRoundTrips) {
  const char* texts[] = {
      "type: charuco\nsquares_x: 5\nsquares_y: 7\nsquare_size: 0.04\nmarker_size: 0.02\ndictionary: DICT_6X6_250\n",
      "type: chessboard\nsquares_x: 10\nsquares_y: 7\nsquare_size: 0.075\n",
      "type: aprilgrid\ntag_cols: 6\ntag_rows: 6\ntag_size: 0.088\ntag_spacing: 0.3\n",
  };
  for (const char* text : texts) {
    const BoardSpec spec = parse_board(std::string("%YAML:1.0\n---\n") + text, "b.yaml");
    const BoardSpec back = parse_board(format_board(spec), "again.yaml");
    EXPECT_EQ(back.type, spec.type);
    EXPECT_DOUBLE_EQ(back.width_m(), spec.width_m());
    EXPECT_DOUBLE_EQ(back.height_m(), spec.height_m());
    EXPECT_EQ(back.dictionary, spec.dictionary);
  }
}

TEST(BoardFile, RefusesWrongTypeAndImpossibleBoards) {
  const std::pair<const char*, const char*> cases[] = {
      {"type: hexboard\nsquares_x: 5\n", "hexboard"},
      {"squares_x: 5\n", "type"},
      {"type: chessboard\nsquares_x: 10\nsquare_size: 0.03\n", "squares_y"},
      {"type: chessboard\nsquares_x: 10\nsquares_y: 7\nsquare_size: 30\n", "metres"},
      {"type: charuco\nsquares_x: 5\nsquares_y: 7\nsquare_size: 0.04\nmarker_size: 0.05\ndictionary: DICT_6X6_250\n", "marker_size"},
      {"type: charuco\nsquares_x: 5\nsquares_y: 7\nsquare_size: 0.04\nmarker_size: 0.02\ndictionary: DICT_9X9\n", "dictionary"},
      {"type: chessboard\nsquares_x: five\nsquares_y: 7\nsquare_size: 0.03\n", "squares_x"},
  };
  for (const auto& [text, word] : cases) {
    try {
      parse_board(std::string("%YAML:1.0\n---\n") + text, "bad_board.yaml");
      FAIL() << "accepted: " << text;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::malformed);
      EXPECT_NE(std::string(e.what()).find("bad_board.yaml"), std::string::npos);
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace facecap::calib
