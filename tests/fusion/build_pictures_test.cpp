// The pictures of facecap build --debug (fusion/build_pictures.h) on cheap real inputs: the standard
// wireframe placed before a camera like the virtual rig's photo camera (a quarter of its size, its
// lens distortion) over a flat synthetic photo, so that every pixel the drawing touches is known; a
// synthetic depth ramp with a hole and a filled blob; flat textures of two sizes with a state image.
// With FACECAP_TEST_IMAGES=DIR, the pictures are kept in DIR to look at.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <numbers>

#include <opencv2/imgproc.hpp>

#include "facecap/core/image_io.h"
#include "facecap/fusion/build_pictures.h"
#include "facecap/fusion/landmark_drawing.h"
#include "facecap/fusion/texture_bake.h"
#include "facecap/fusion/wireframe.h"
#include "test_support.h"

namespace facecap::fusion {
namespace {

using test::thrown_kind;

// The virtual rig's photo camera (sim/rig_model.cpp) at a quarter of its size: 320x256, its lens.
const CameraModel kCamera(320, 256, {600, 600.48, 161.25, 125.75, -0.09, 0.14, 0.0004, -0.0003, 0});
// The nose tip (z = -0.076 in the wireframe's frame) 0.7 m along the camera's axis, as the rig stages the subject.
const Eigen::Vector3f kMeshOffset(0, -0.01f, 0.776f);
const cv::Vec3b kPhotoColour(70, 80, 90);
// Points the operator placed: the chin, the nose tip and the jaw's start, far from each other.
const std::vector<int> kOperatorPoints = {0, 8, 30};

struct FitScene {
  StandardWireframe wireframe = load_standard_wireframe();
  blend::Mesh mesh;  // in the camera's frame
  cv::Mat photo;
  std::vector<cv::Point2d> landmarks;  // the iBUG vertices' pixels, rounded to pixel centres
  std::vector<bool> from_operator;
  // 68 points in a row along the top, away from the face: for the tests that look at the wireframe
  // alone, where crosses over it would hide its lines.
  std::vector<cv::Point2d> aside;
  std::vector<bool> used;  // the vertices a triangle uses (the eyes' and mouth's insides are cut out)
};

const FitScene& fit_scene() {
  static const FitScene s = [] {
    FitScene out;
    out.mesh = out.wireframe.mesh;
    out.mesh.positions.colwise() += kMeshOffset;
    out.photo = cv::Mat(kCamera.height(), kCamera.width(), CV_8UC3, kPhotoColour);
    out.from_operator.assign(68, false);
    for (int i : kOperatorPoints) out.from_operator[std::size_t(i)] = true;
    for (int v : out.wireframe.ibug68) {
      const auto p = kCamera.project(out.mesh.positions.col(v).cast<double>());
      out.landmarks.emplace_back(std::round(p->x()), std::round(p->y()));
    }
    for (int i = 0; i < 68; ++i) out.aside.emplace_back(8 + 4 * i, 4);
    out.used.assign(std::size_t(out.mesh.vertex_count()), false);
    for (int t = 0; t < out.mesh.triangle_count(); ++t)
      for (int k = 0; k < 3; ++k) out.used[std::size_t(out.mesh.triangles(k, t))] = true;
    return out;
  }();
  return s;
}

void keep(const std::string& name, const cv::Mat& picture) {
  if (const char* dir = std::getenv("FACECAP_TEST_IMAGES")) write_image(std::filesystem::path(dir) / name, picture);
}

// Pixels where two pictures differ, as CV_8U 255.
cv::Mat changed(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff, any;
  cv::absdiff(a, b, diff);
  cv::transform(diff, any, cv::Matx13f(1, 1, 1));
  return any > 0;
}

// Largest channel difference between a pixel and a colour.
int colour_distance(const cv::Vec3b& pixel, const cv::Scalar& colour) {
  int d = 0;
  for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(pixel[c]) - int(colour[c])));
  return d;
}

cv::Point pixel_of(const cv::Point2d& p) { return {int(std::lround(p.x)), int(std::lround(p.y))}; }

cv::Mat fit_picture(const blend::Mesh& mesh) {
  const FitScene& s = fit_scene();
  return draw_fit_over_photo(s.photo, s.landmarks, s.from_operator, mesh, kCamera);
}

// The wireframe with the landmarks aside.
cv::Mat wire_picture(const blend::Mesh& mesh) {
  const FitScene& s = fit_scene();
  return draw_fit_over_photo(s.photo, s.aside, s.from_operator, mesh, kCamera);
}

TEST(BuildPicturesFit, IsEightBitColourOfThePhotosSizeForAnyPhotoType) {
  const FitScene& s = fit_scene();
  const cv::Mat grey16(s.photo.size(), CV_16UC1, cv::Scalar(20000));
  for (const cv::Mat& photo : {s.photo, grey16}) {
    const cv::Mat out = draw_fit_over_photo(photo, s.landmarks, s.from_operator, s.mesh, kCamera);
    EXPECT_EQ(out.type(), CV_8UC3);
    EXPECT_EQ(out.size(), photo.size());
  }
  EXPECT_EQ(s.photo.at<cv::Vec3b>(0, 0), kPhotoColour) << "the photo must not be drawn on";
}

// The wireframe's lines pass through its projected vertices and nowhere far from the face. At this
// size the fine mesh's edges would be 1-2 px apart; the picture draws the edges of the mesh it was
// subdivided from (MediaPipe's, vertices 0..467), which pass through those vertices, and leaves
// room between them.
TEST(BuildPicturesFit, WireframeEdgesLieOnTheProjectedMeshOnly) {
  const FitScene& s = fit_scene();
  keep("fit.png", fit_picture(s.mesh));
  const cv::Mat wire = changed(wire_picture(s.mesh), wire_picture(blend::Mesh{}));

  std::vector<cv::Point2f> pixels;
  int on_line = 0, corners = 0;
  for (int v = 0; v < s.mesh.vertex_count(); ++v) {
    const auto p = kCamera.project(s.mesh.positions.col(v).cast<double>());
    ASSERT_TRUE(p && kCamera.in_image(*p)) << "vertex " << v << " out of the test's view";
    pixels.emplace_back(float(p->x()), float(p->y()));
    if (v < StandardWireframe::kOriginalVertexCount && s.used[std::size_t(v)]) {
      ++corners;
      on_line += wire.at<std::uint8_t>(pixel_of({p->x(), p->y()})) != 0;
    }
  }
  // A frontal face: all but the few corners on back-facing folds of the outline carry a front edge.
  EXPECT_GT(on_line, 0.97 * corners) << on_line << " of " << corners;
  // Nothing beyond the vertices' bounding box plus the 1-pixel anti-aliasing fringe.
  cv::Rect face = cv::boundingRect(pixels);
  face = cv::Rect(face.x - 2, face.y - 2, face.width + 4, face.height + 4);
  cv::Mat outside = wire.clone();
  outside(face & cv::Rect(0, 0, wire.cols, wire.rows)).setTo(0);
  EXPECT_EQ(cv::countNonZero(outside), 0);
  // Lines over the whole face, with the photo showing between them: the fine mesh's lines (1-2 px
  // apart, each 2 px wide anti-aliased) leave 0.4% of the face untouched, MediaPipe's 15%.
  std::vector<cv::Point> hull;
  cv::convexHull(std::vector<cv::Point>(pixels.begin(), pixels.end()), hull);
  cv::Mat inside = cv::Mat::zeros(wire.size(), CV_8U);
  cv::fillConvexPoly(inside, hull, 255);
  const double covered = cv::countNonZero(wire & inside) / double(cv::countNonZero(inside));
  EXPECT_GT(covered, 0.5);
  EXPECT_LT(covered, 0.92) << "a wash of lines";
}

// The open boundaries (here the face's outline) are drawn in their own, stronger colour.
TEST(BuildPicturesFit, BoundaryIsStrongerThanInteriorEdges) {
  const FitScene& s = fit_scene();
  const cv::Mat out = wire_picture(s.mesh);
  // The colour nearest the boundary's among the pixels around each vertex (a line one pixel wide
  // covers the vertex's rounded pixel only partly), averaged.
  auto mean_distance = [&](const std::vector<int>& vertices) {
    double sum = 0;
    for (int v : vertices) {
      const auto p = kCamera.project(s.mesh.positions.col(v).cast<double>());
      const cv::Point c = pixel_of({p->x(), p->y()});
      int nearest = 255;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          nearest = std::min(nearest, colour_distance(out.at<cv::Vec3b>(c + cv::Point(dx, dy)), kWireframeBoundaryColour));
      sum += nearest;
    }
    return sum / double(vertices.size());
  };
  std::vector<int> cheek_corners;
  for (int v : s.wireframe.vertices_in(FaceRegion::cheek_left))
    if (v < StandardWireframe::kOriginalVertexCount) cheek_corners.push_back(v);
  const double outline = mean_distance(s.wireframe.boundary_loops.at("outline"));
  // The photo is 185 levels from the boundary colour's blue: 0.8 of that colour leaves ~40, an
  // interior edge's 0.3 of white ~130.
  EXPECT_LT(outline, 70);
  EXPECT_GT(mean_distance(cheek_corners), outline + 50);
}

// Triangles facing away are left out: with every triangle's winding reversed, the picture draws
// only what faced away before (the folds at the outline and the nostrils), a small part of it.
// Behind the camera nothing projects.
TEST(BuildPicturesFit, BackFacingAndBehindTheCameraAreLeftOut) {
  const FitScene& s = fit_scene();
  const cv::Mat landmarks_only = wire_picture(blend::Mesh{});
  blend::Mesh reversed = s.mesh;
  reversed.triangles.row(1).swap(reversed.triangles.row(2));
  const int front = cv::countNonZero(changed(wire_picture(s.mesh), landmarks_only));
  const int back = cv::countNonZero(changed(wire_picture(reversed), landmarks_only));
  EXPECT_LT(back, front / 10) << back << " of " << front;
  blend::Mesh behind = s.wireframe.mesh;
  behind.positions.colwise() -= kMeshOffset;
  EXPECT_EQ(cv::countNonZero(changed(wire_picture(behind), landmarks_only)), 0);
}

// Each landmark's pixel shows its source's colour, where no other point's cross of the other
// colour is near enough to cover it.
TEST(BuildPicturesFit, LandmarksInTheirSourcesColours) {
  const FitScene& s = fit_scene();
  const cv::Mat out = fit_picture(blend::Mesh{});
  constexpr double kNeighbourPx = 6;  // twice a cross's arm at this face size, and some
  int operator_checked = 0, detector_checked = 0;
  for (std::size_t i = 0; i < 68; ++i) {
    bool crowded = false;
    for (std::size_t j = 0; j < 68; ++j)
      crowded |= j != i && s.from_operator[j] != s.from_operator[i] && cv::norm(s.landmarks[j] - s.landmarks[i]) < kNeighbourPx;
    if (crowded) continue;
    const cv::Vec3b pixel = out.at<cv::Vec3b>(pixel_of(s.landmarks[i]));
    const cv::Scalar& expected = s.from_operator[i] ? kOperatorLandmarkColour : kDetectorLandmarkColour;
    // Anti-aliasing blends a cross's centre with the photo by at most a few levels.
    EXPECT_LE(colour_distance(pixel, expected), 12) << "point " << i;
    (s.from_operator[i] ? operator_checked : detector_checked)++;
  }
  EXPECT_EQ(operator_checked, int(kOperatorPoints.size()));
  EXPECT_GT(detector_checked, 50);
}

TEST(BuildPicturesFit, BadInputsAreRefused) {
  const FitScene& s = fit_scene();
  const auto draw = [&](const cv::Mat& photo, std::vector<cv::Point2d> points, std::vector<bool> sources,
                        const CameraModel& camera) {
    return thrown_kind([&] { draw_fit_over_photo(photo, points, sources, s.mesh, camera); });
  };
  std::vector<cv::Point2d> short_points(s.landmarks.begin(), s.landmarks.end() - 1);
  std::vector<bool> short_sources(s.from_operator.begin(), s.from_operator.end() - 1);
  std::vector<cv::Point2d> nan_point = s.landmarks;
  nan_point[5].x = std::nan("");
  const CameraModel other_size(640, 512, kCamera.params());
  EXPECT_EQ(draw(cv::Mat(), s.landmarks, s.from_operator, kCamera), ErrorKind::inconsistent);
  EXPECT_EQ(draw(cv::Mat(s.photo.size(), CV_32FC3), s.landmarks, s.from_operator, kCamera), ErrorKind::inconsistent);
  EXPECT_EQ(draw(s.photo, short_points, short_sources, kCamera), ErrorKind::inconsistent);
  EXPECT_EQ(draw(s.photo, s.landmarks, short_sources, kCamera), ErrorKind::inconsistent);
  EXPECT_EQ(draw(s.photo, nan_point, s.from_operator, kCamera), ErrorKind::inconsistent);
  std::vector<cv::Point2d> far_point = s.landmarks;
  far_point[5].y = 1e12;
  EXPECT_EQ(draw(s.photo, far_point, s.from_operator, kCamera), ErrorKind::inconsistent);
  EXPECT_EQ(draw(s.photo, s.landmarks, s.from_operator, other_size), ErrorKind::inconsistent);
  blend::Mesh broken = s.mesh;
  broken.triangles(0, 0) = broken.vertex_count();
  EXPECT_EQ(thrown_kind([&] { draw_fit_over_photo(s.photo, s.landmarks, s.from_operator, broken, kCamera); }),
            ErrorKind::inconsistent);
}

// ---- the registered depth

constexpr int kDepthW = 320, kDepthH = 256;
constexpr float kNearM = 0.65f, kFarM = 0.75f;
const cv::Rect kNoDepth(220, 20, 80, 60);  // a hole, away from the scale in the bottom-left corner
const cv::Point kBlobCentre(120, 90);
constexpr int kBlobRadius = 18;

// Depth growing downwards from kNearM to kFarM, NaN in kNoDepth, and a dozen flyers at 5 m that
// a min/max range would stretch the colours over.
cv::Mat depth_ramp() {
  cv::Mat depth(kDepthH, kDepthW, CV_32F);
  for (int y = 0; y < kDepthH; ++y) depth.row(y).setTo(kNearM + (kFarM - kNearM) * float(y) / float(kDepthH - 1));
  depth(kNoDepth).setTo(std::numeric_limits<float>::quiet_NaN());
  for (int i = 0; i < 12; ++i) depth.at<float>(150, 150 + i) = 5.0f;
  return depth;
}

cv::Mat blob_mask() {
  cv::Mat filled = cv::Mat::zeros(kDepthH, kDepthW, CV_8U);
  cv::circle(filled, kBlobCentre, kBlobRadius, 255, cv::FILLED);
  return filled;
}

TEST(BuildPicturesDepth, RangeIsRobustToFlyers) {
  const DepthRange range = robust_depth_range(depth_ramp());
  // The ramp's 2nd and 98th percentiles lie 2% of its span from its ends (the hole takes rows from
  // its top only a little: 1.5 mm of slack), the flyers do not count.
  EXPECT_NEAR(range.near_m, kNearM + 0.02 * (kFarM - kNearM), 0.0015);
  EXPECT_NEAR(range.far_m, kFarM - 0.02 * (kFarM - kNearM), 0.0015);
  const cv::Mat none(8, 8, CV_32F, cv::Scalar(std::nan("")));
  EXPECT_TRUE(robust_depth_range(none).empty());
  const DepthRange flat = robust_depth_range(cv::Mat(8, 8, CV_32F, cv::Scalar(0.7)));
  EXPECT_NEAR(flat.far_m - flat.near_m, 0.001, 1e-9);
}

// Shoulders 20 cm behind the face, a third of the map: the colours still span the face alone.
TEST(BuildPicturesDepth, RangeStopsTenCentimetresBehindTheFace) {
  cv::Mat depth = depth_ramp();
  depth(cv::Rect(0, kDepthH * 2 / 3, kDepthW, kDepthH / 3)).setTo(kFarM + 0.2f);
  const DepthRange range = robust_depth_range(depth);
  EXPECT_NEAR(range.far_m - range.near_m, 0.1, 1e-9);
  EXPECT_LT(range.near_m, kNearM + 0.003);
}

TEST(BuildPicturesDepth, ColoursNearRedFarBlueHoleBlack) {
  const cv::Mat out = draw_registered_depth(depth_ramp(), cv::Mat());
  keep("depth_unfilled.png", out);
  ASSERT_EQ(out.type(), CV_8UC3);
  ASSERT_EQ(out.size(), cv::Size(kDepthW, kDepthH));
  for (int y = kNoDepth.y; y < kNoDepth.br().y; ++y)
    for (int x = kNoDepth.x; x < kNoDepth.br().x; ++x) ASSERT_EQ(out.at<cv::Vec3b>(y, x), cv::Vec3b(0, 0, 0)) << x << "," << y;
  const cv::Vec3b near = out.at<cv::Vec3b>(6, kDepthW / 2), far = out.at<cv::Vec3b>(kDepthH - 6, kDepthW - 6);
  EXPECT_GT(near[2], near[0] + 50) << "near not red";
  EXPECT_GT(far[0], far[2] + 50) << "far not blue";
  EXPECT_NE(out.at<cv::Vec3b>(kDepthH / 2, 20), cv::Vec3b(0, 0, 0));
}

// The scale in the bottom-left corner spans the whole map (red at its near end) over rows that are
// otherwise blue, with its labels in light text.
TEST(BuildPicturesDepth, ScaleBarInTheCorner) {
  const cv::Mat out = draw_registered_depth(depth_ramp(), cv::Mat());
  const cv::Mat corner = out(cv::Rect(0, kDepthH * 4 / 5, kDepthW / 2, kDepthH / 5));
  int red = 0, light = 0;
  for (auto it = corner.begin<cv::Vec3b>(); it != corner.end<cv::Vec3b>(); ++it) {
    red += (*it)[2] > 150 && (*it)[0] < 100;
    light += (*it)[0] > 200 && (*it)[1] > 200 && (*it)[2] > 200;
  }
  EXPECT_GT(red, 10);
  EXPECT_GT(light, 10);
  const cv::Mat none = draw_registered_depth(cv::Mat(kDepthH, kDepthW, CV_32F, cv::Scalar(std::nan(""))), cv::Mat());
  EXPECT_EQ(none.at<cv::Vec3b>(10, 10), cv::Vec3b(0, 0, 0));
}

TEST(BuildPicturesDepth, FilledPixelsAreMarked) {
  const cv::Mat depth = depth_ramp(), filled = blob_mask();
  const cv::Mat marked = draw_registered_depth(depth, filled);
  keep("depth.png", marked);
  const cv::Mat differs = changed(marked, draw_registered_depth(depth, cv::Mat()));
  // A third of the blob's pixels lie on the hatch's stripes (two pixels of every six).
  EXPECT_GT(cv::countNonZero(differs & filled), cv::countNonZero(filled) / 4);
  EXPECT_EQ(cv::countNonZero(differs & ~filled), 0);
}

TEST(BuildPicturesDepth, BadInputsAreRefused) {
  const cv::Mat depth = depth_ramp();
  EXPECT_EQ(thrown_kind([&] { draw_registered_depth(cv::Mat(), cv::Mat()); }), ErrorKind::inconsistent);
  EXPECT_EQ(thrown_kind([&] { draw_registered_depth(cv::Mat(8, 8, CV_64F, cv::Scalar(0.7)), cv::Mat()); }),
            ErrorKind::inconsistent);
  EXPECT_EQ(thrown_kind([&] { draw_registered_depth(depth, cv::Mat::zeros(10, 10, CV_8U)); }), ErrorKind::inconsistent);
  EXPECT_EQ(thrown_kind([&] { draw_registered_depth(depth, cv::Mat::zeros(depth.size(), CV_16U)); }),
            ErrorKind::inconsistent);
}

// ---- the textures side by side

const cv::Vec3b kNeutralColour(40, 160, 90), kSmileColour(200, 120, 30);
constexpr int kTile = 64;

// A 512-texel neutral whose right half the photo did not see (back-facing) above a band outside
// the layout (no_surface), and a 128-texel take seen everywhere: two sizes, both scaled to the tile.
struct TextureScene {
  std::vector<std::string> names{"neutral", "smile"};
  std::vector<cv::Mat> textures{cv::Mat(512, 512, CV_8UC3, kNeutralColour), cv::Mat(128, 128, CV_8UC3, kSmileColour)};
  std::vector<cv::Mat> states{cv::Mat(512, 512, CV_8U, cv::Scalar(int(TexelState::seen))), cv::Mat()};
  TextureScene() {
    states[0](cv::Rect(256, 0, 256, 512)).setTo(int(TexelState::back_facing));
    states[0](cv::Rect(0, 448, 512, 64)).setTo(int(TexelState::no_surface));
  }
};

TEST(BuildPicturesTextures, TilesInTheirPlacesTintedWhereUnseen) {
  const TextureScene s;
  const cv::Mat out = draw_textures_side_by_side(s.names, s.textures, s.states, kTile);
  keep("textures.png", out);
  const TextureSheetLayout layout = texture_sheet_layout(2, kTile);
  ASSERT_EQ(layout.columns, 2);
  ASSERT_EQ(layout.rows, 1);
  ASSERT_EQ(out.type(), CV_8UC3);
  ASSERT_EQ(out.size(), layout.size());
  const cv::Mat neutral = out(layout.tile(0)), smile = out(layout.tile(1));
  EXPECT_EQ(neutral.at<cv::Vec3b>(kTile / 4, kTile / 4), kNeutralColour) << "seen";
  EXPECT_EQ(neutral.at<cv::Vec3b>(kTile - 2, kTile - 4), kNeutralColour) << "no surface";
  const cv::Vec3b tinted = neutral.at<cv::Vec3b>(kTile / 4, kTile * 3 / 4);
  EXPECT_GT(colour_distance(tinted, cv::Scalar(kNeutralColour)), 40) << "unseen not tinted";
  EXPECT_LT(colour_distance(tinted, kUnseenTexelTint), colour_distance(kNeutralColour, kUnseenTexelTint));
  for (int y : {0, kTile / 2, kTile - 1})
    for (int x : {0, kTile / 2, kTile - 1}) EXPECT_EQ(smile.at<cv::Vec3b>(y, x), kSmileColour) << x << "," << y;
  // A label's band holds its name in light text; the margin between the tiles stays background.
  for (int i = 0; i < 2; ++i) {
    cv::Mat light;
    cv::inRange(out(layout.label(i)), cv::Scalar(150, 150, 150), cv::Scalar(255, 255, 255), light);
    EXPECT_GT(cv::countNonZero(light), 20) << "label " << i;
  }
  const int gap_x = layout.tile(0).br().x + 1;
  EXPECT_EQ(out.at<cv::Vec3b>(layout.tile(0).y + kTile / 2, gap_x), cv::Vec3b(40, 40, 40));
}

TEST(BuildPicturesTextures, GridGrowsInSquareRows) {
  const TextureSheetLayout three = texture_sheet_layout(3, kTile), twelve = texture_sheet_layout(12, kTile);
  EXPECT_EQ(three.columns, 2);
  EXPECT_EQ(three.rows, 2);
  EXPECT_EQ(three.tile(2).x, three.tile(0).x);
  EXPECT_GT(three.tile(2).y, three.tile(1).br().y);
  EXPECT_EQ(twelve.columns, 4);
  EXPECT_EQ(twelve.rows, 3);
  const cv::Rect sheet(cv::Point(0, 0), twelve.size());
  for (int i = 0; i < 12; ++i) {
    EXPECT_EQ(twelve.tile(i) & sheet, twelve.tile(i)) << i;
    EXPECT_EQ((twelve.tile(i) & twelve.label(i)).area(), 0) << i;
    if (i > 0) {
      EXPECT_EQ((twelve.tile(i) & twelve.tile(i - 1)).area(), 0) << i;
    }
  }
}

TEST(BuildPicturesTextures, BadInputsAreRefused) {
  const TextureScene s;
  auto draw = [](std::vector<std::string> names, std::vector<cv::Mat> textures, std::vector<cv::Mat> states, int tile) {
    return thrown_kind([&] { draw_textures_side_by_side(names, textures, states, tile); });
  };
  EXPECT_EQ(draw({"neutral"}, s.textures, s.states, kTile), ErrorKind::inconsistent);
  EXPECT_EQ(draw(s.names, s.textures, {s.states[0]}, kTile), ErrorKind::inconsistent);
  EXPECT_EQ(draw(s.names, s.textures, s.states, 8), ErrorKind::usage);
  EXPECT_EQ(draw({}, {}, {}, kTile), ErrorKind::inconsistent);
  EXPECT_EQ(draw(s.names, {s.textures[0], cv::Mat()}, {}, kTile), ErrorKind::inconsistent);
  EXPECT_EQ(draw(s.names, {s.textures[0], cv::Mat(128, 96, CV_8UC3)}, {}, kTile), ErrorKind::inconsistent);
  EXPECT_EQ(draw(s.names, s.textures, {s.states[0], cv::Mat(64, 64, CV_8U)}, kTile), ErrorKind::inconsistent);
}

}  // namespace
}  // namespace facecap::fusion
