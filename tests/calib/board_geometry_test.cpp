// Board geometry and rendering, checked against the libraries that detect the boards: what we
// render must be read back by libapriltag / cv::aruco at the positions our geometry promises.
#include <gtest/gtest.h>

#include <map>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/imgproc.hpp>

#include "facecap/calib/board.h"
#include "facecap/calib/board_detector.h"
#include "facecap/calib/board_render.h"
#include "facecap/calib/tag_detector.h"
#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "facecap/core/image_io.h"
#include "test_support.h"

namespace facecap::calib {
namespace {

BoardSpec board(const std::string& text) { return parse_board("%YAML:1.0\n---\n" + text, "board.yaml"); }

const char* kCharucoApriltag = "type: charuco_apriltag\nsquares_x: 9\nsquares_y: 7\nsquare_size: 0.03\nmarker_size: 0.022\ndictionary: tag36h11\n";
const char* kCharuco = "type: charuco\nsquares_x: 5\nsquares_y: 7\nsquare_size: 0.04\nmarker_size: 0.02\ndictionary: DICT_6X6_250\n";
const char* kChessboard = "type: chessboard\nsquares_x: 10\nsquares_y: 8\nsquare_size: 0.075\n";
const char* kAprilgrid = "type: aprilgrid\ntag_cols: 6\ntag_rows: 5\ntag_size: 0.03\ntag_spacing: 0.3\n";

Eigen::Vector2d to_pixel(const Eigen::Vector3d& p, double ppm, int margin) {
  return Eigen::Vector2d(margin - 0.5 + p.x() * ppm, margin - 0.5 + p.y() * ppm);
}

TEST(BoardGeometry, CornerCountsIdsAndPositions) {
  const auto chess = board_corners(board(kChessboard));
  ASSERT_EQ(chess.size(), 9u * 7u);  // the procam board: 9x7 inner corners
  EXPECT_EQ(chess[10].id, 10);
  EXPECT_DOUBLE_EQ(chess[10].position.x(), 2 * 0.075);  // corner (1, 1)
  EXPECT_DOUBLE_EQ(chess[10].position.y(), 2 * 0.075);
  const auto grid = board_corners(board(kAprilgrid));
  ASSERT_EQ(grid.size(), 4u * 30u);
  // Tag 7 = column 1, row 1; its bottom-right corner (k = 2) is one pitch plus one tag in.
  EXPECT_NEAR(grid[4 * 7 + 2].position.x(), 0.03 * 1.3 + 0.03, 1e-12);
  EXPECT_NEAR(grid[4 * 7 + 2].position.y(), 0.03 * 1.3 + 0.03, 1e-12);
  EXPECT_EQ(board_tags(board(kCharucoApriltag)).size(), 31u);  // 63 squares, 31 white
  EXPECT_TRUE(board_tags(board(kChessboard)).empty());
}

// Our charuco layout must be OpenCV's: same corner positions and marker corners for each id.
TEST(BoardGeometry, CharucoMatchesOpenCV) {
  const BoardSpec spec = board(kCharuco);
  auto dict = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_6X6_250);
  auto cv_board = cv::aruco::CharucoBoard::create(5, 7, 0.04f, 0.02f, dict);
  const auto corners = board_corners(spec);
  ASSERT_EQ(corners.size(), cv_board->chessboardCorners.size());
  for (size_t i = 0; i < corners.size(); ++i) {
    EXPECT_NEAR(corners[i].position.x(), cv_board->chessboardCorners[i].x, 1e-6);
    EXPECT_NEAR(corners[i].position.y(), cv_board->chessboardCorners[i].y, 1e-6);
  }
  const auto tags = board_tags(spec);
  ASSERT_EQ(tags.size(), cv_board->ids.size());
  for (size_t m = 0; m < tags.size(); ++m) {
    ASSERT_EQ(tags[m].id, cv_board->ids[m]);
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR(tags[m].corners[k].x(), cv_board->objPoints[m][k].x, 1e-6) << m << " " << k;
      EXPECT_NEAR(tags[m].corners[k].y(), cv_board->objPoints[m][k].y, 1e-6) << m << " " << k;
    }
  }
}

// The raster is the exact area coverage: total darkness equals the black area of the print.
TEST(BoardRender, CoverageIsExact) {
  const BoardSpec spec = board(kCharucoApriltag);
  double black_area = 0;
  for (const BoardRect& r : board_black_rects(spec)) black_area += (r.x1 - r.x0) * (r.y1 - r.y0);
  const double ppm = 3333.3;  // edges fall between pixels
  const cv::Mat image = render_board(spec, ppm, 17);
  EXPECT_EQ(image.type(), CV_8UC1);
  EXPECT_EQ(image.cols, 2 * 17 + static_cast<int>(std::ceil(spec.width_m() * ppm)));
  const double darkness = cv::sum(255.0 - cv::Mat_<double>(image))[0] / 255.0;
  // Rounding each pixel to 8 bits loses at most half a level per edge pixel.
  EXPECT_NEAR(darkness, black_area * ppm * ppm, 0.002 * black_area * ppm * ppm);
  EXPECT_EQ(image.at<unsigned char>(0, 0), 255);    // white margin
  EXPECT_EQ(image.at<unsigned char>(20, 20), 0);    // square (0, 0) is black
}

// libapriltag reads every tag of a rendered charuco_apriltag board and aprilgrid, at our corners.
TEST(BoardRender, LibapriltagReadsRenderedTagsAtTheirCorners) {
  for (const char* text : {kCharucoApriltag, kAprilgrid}) {
    const BoardSpec spec = board(text);
    const double ppm = 4000;  // 0.022 m tag = 88 px: 11 px per cell
    const int margin = 40;
    const cv::Mat image = render_board(spec, ppm, margin);
    TagDetectorOptions options;
    options.refine_edges = false;
    const auto found = TagDetector(options).detect(image);
    const auto tags = board_tags(spec);
    ASSERT_EQ(found.size(), tags.size()) << text;
    for (size_t i = 0; i < found.size(); ++i) {
      ASSERT_EQ(found[i].id, tags[i].id);
      for (int k = 0; k < 4; ++k) {
        // Sharp synthetic edges: libapriltag's line fits land within a few hundredths of a pixel.
        const Eigen::Vector2d expect = to_pixel(tags[i].corners[k], ppm, margin);
        EXPECT_LT((found[i].corners[k] - expect).norm(), 0.1) << text << " tag " << tags[i].id << " corner " << k
                                                              << " at " << found[i].corners[k].transpose()
                                                              << " expected " << expect.transpose();
      }
    }
  }
}

// cv::aruco reads our charuco render, markers and interpolated corners where we put them.
// An image of a channel count the detectors cannot read is the caller's input: refused by kind,
// not by an OpenCV assertion.
TEST(BoardDetector, RefusesAnImageOfTwoChannels) {
  const BoardDetector detector(board(kCharucoApriltag));
  EXPECT_EQ(test::thrown_kind([&] { (void)detector.detect(cv::Mat(40, 40, CV_8UC2, cv::Scalar(0, 0))); }),
            ErrorKind::malformed);
  EXPECT_EQ(test::thrown_kind([&] { (void)detector.detect(cv::Mat(40, 40, CV_8UC3, cv::Scalar(0, 0, 0))); }),
            std::nullopt);
}

TEST(BoardRender, ArucoReadsRenderedCharuco) {
  const BoardSpec spec = board(kCharuco);
  const double ppm = 5000;
  const int margin = 30;
  const cv::Mat image = render_board(spec, ppm, margin);
  auto dict = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_6X6_250);
  std::vector<int> ids;
  std::vector<std::vector<cv::Point2f>> marker_corners;
  cv::aruco::detectMarkers(image, dict, marker_corners, ids);
  const auto tags = board_tags(spec);
  ASSERT_EQ(ids.size(), tags.size());
  for (size_t i = 0; i < ids.size(); ++i) {
    const BoardTag& tag = tags[static_cast<size_t>(ids[i])];
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d expect = to_pixel(tag.corners[k], ppm, margin);
      // aruco's contour corners without refinement: within a pixel.
      EXPECT_LT((Eigen::Vector2d(marker_corners[i][k].x, marker_corners[i][k].y) - expect).norm(), 1.0);
    }
  }
}

TEST(BoardRenderCommand, WritesPngSvgPdfAtTrueScale) {
  test::ScratchDir dir("board_render");
  test::write_text(dir / "board.yaml", std::string("%YAML:1.0\n---\n") + kCharucoApriltag);
  auto r = test::run_facecap({"board", "render", "--board", (dir / "board.yaml").string(), "--out",
                              (dir / "b.png").string(), "--dpi", "150"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const cv::Mat png = read_image(dir / "b.png");
  // 270 mm + 2 x 15 mm margins at 150 dpi.
  EXPECT_NEAR(png.cols, 0.300 / 0.0254 * 150, 2.0);
  // The pattern in the PNG is read by libapriltag: all 31 tags.
  EXPECT_EQ(TagDetector().detect(png).size(), 31u);
  r = test::run_facecap({"board", "render", "--board", (dir / "board.yaml").string(), "--out", (dir / "b.svg").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string svg = read_file(dir / "b.svg");
  // 300 mm page = 850.39 pt.
  EXPECT_NE(svg.find("width=\"850.39"), std::string::npos) << svg.substr(0, 300);
  r = test::run_facecap({"board", "render", "--board", (dir / "board.yaml").string(), "--out", (dir / "b.pdf").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string pdf = read_file(dir / "b.pdf");
  EXPECT_EQ(pdf.substr(0, 5), "%PDF-");
  EXPECT_NE(pdf.find("850.39"), std::string::npos);  // MediaBox width in points
  // Bad input: a wrong board type exits 3 naming the file; an unknown extension is usage (2).
  test::write_text(dir / "bad.yaml", "%YAML:1.0\n---\ntype: hexboard\n");
  r = test::run_facecap({"board", "render", "--board", (dir / "bad.yaml").string(), "--out", (dir / "x.png").string()});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("bad.yaml"), std::string::npos);
  r = test::run_facecap({"board", "render", "--board", (dir / "board.yaml").string(), "--out", (dir / "x.gif").string()});
  EXPECT_EQ(r.exit_code, 2);
}

}  // namespace
}  // namespace facecap::calib
