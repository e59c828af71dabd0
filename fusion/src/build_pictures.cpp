#include "facecap/fusion/build_pictures.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_set>

#include <opencv2/imgproc.hpp>

#include "facecap/core/error.h"
#include "facecap/fusion/face_box.h"
#include "facecap/fusion/ibug68.h"
#include "facecap/fusion/landmark_drawing.h"
#include "facecap/fusion/mesh_boundary.h"
#include "facecap/fusion/texture_bake.h"
#include "lens_reach.h"
#include "subdivision_edges.h"

namespace facecap::fusion {
namespace {

constexpr const char* kFitPicture = "fit picture";
constexpr const char* kDepthPicture = "depth picture";
constexpr const char* kTextureSheet = "texture sheet";

void require(bool ok, const std::string& picture, const std::string& problem) {
  if (!ok) throw Error(ErrorKind::inconsistent, picture, problem);
}

// A copy of `image` as 8-bit BGR, for drawing on; `what` names it in errors.
cv::Mat drawable_copy(const cv::Mat& image, const std::string& picture, const std::string& what) {
  require(!image.empty(), picture, what + " is empty");
  require(image.depth() == CV_8U || image.depth() == CV_16U, picture, what + " is neither 8- nor 16-bit");
  require(image.channels() == 1 || image.channels() == 3 || image.channels() == 4, picture,
          what + " has " + std::to_string(image.channels()) + " channels, not 1, 3 or 4");
  return bgr8(image).clone();
}

// Sub-pixel drawing: OpenCV's shift bits.
constexpr int kShift = 4;
cv::Point fixed(const cv::Point2d& p) { return {cvRound(p.x * (1 << kShift)), cvRound(p.y * (1 << kShift))}; }

// Lays `colour` over `out` (CV_8UC3) with the opacity `opacity` * mask / 255 per pixel.
void blend_in(cv::Mat& out, const cv::Mat& mask, const cv::Scalar& colour, double opacity) {
  for (int y = 0; y < out.rows; ++y) {
    const std::uint8_t* m = mask.ptr<std::uint8_t>(y);
    cv::Vec3b* o = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < out.cols; ++x) {
      if (m[x] == 0) continue;
      const double a = opacity * m[x] / 255.0;
      for (int c = 0; c < 3; ++c) o[x][c] = cv::saturate_cast<std::uint8_t>(o[x][c] * (1 - a) + colour[c] * a);
    }
  }
}

// Text in `box`, vertically centred, at its left or right end, shrunk until it fits the box's width.
enum class Align { left, right };
void put_label(cv::Mat& out, const std::string& text, const cv::Rect& box, const cv::Scalar& colour,
               Align align = Align::left) {
  constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
  constexpr int kInset = 2;
  double scale = box.height * 0.028;
  int baseline = 0;
  cv::Size size = cv::getTextSize(text, kFont, scale, 1, &baseline);
  if (size.width > box.width - 2 * kInset) {
    scale *= double(box.width - 2 * kInset) / size.width;
    size = cv::getTextSize(text, kFont, scale, 1, &baseline);
  }
  const int x = align == Align::left ? box.x + kInset : box.br().x - kInset - size.width;
  cv::putText(out, text, cv::Point(x, box.y + (box.height + size.height) / 2), kFont, scale, colour, 1, cv::LINE_AA);
}

// ---- the fit over the photo

// The pixel of each vertex; NaN where the lens cannot show it (behind the camera, or beyond the
// radius where the lens model folds back and a far point would land on the image).
std::vector<cv::Point2d> vertex_pixels(const Eigen::Matrix3Xf& positions, const CameraModel& camera) {
  const double max_radius_squared = internal::monotonic_radius_squared(camera);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<cv::Point2d> pixels(static_cast<std::size_t>(positions.cols()), {nan, nan});
  for (Eigen::Index v = 0; v < positions.cols(); ++v) {
    const Eigen::Vector3d p = positions.col(v).cast<double>();
    if (!internal::within_lens(p.x(), p.y(), p.z(), max_radius_squared)) continue;
    if (const auto pixel = camera.project(p)) pixels[static_cast<std::size_t>(v)] = {pixel->x(), pixel->y()};
  }
  return pixels;
}

bool shown(const cv::Point2d& p) { return std::isfinite(p.x); }

std::uint64_t edge_key(int from, int to) { return (std::uint64_t(std::uint32_t(from)) << 32) | std::uint32_t(to); }

// The triangles that face the camera (at the origin; counter-clockwise seen from outside) with all
// three corners shown, and the directed edges they run.
struct FrontFaces {
  std::vector<int> triangles;
  std::unordered_set<std::uint64_t> edges;
};
FrontFaces front_faces(const blend::Mesh& mesh, const std::vector<cv::Point2d>& pixels) {
  FrontFaces front;
  for (int t = 0; t < mesh.triangle_count(); ++t) {
    const Eigen::Vector3i tri = mesh.triangles.col(t);
    if (!shown(pixels[tri[0]]) || !shown(pixels[tri[1]]) || !shown(pixels[tri[2]])) continue;
    const Eigen::Vector3f a = mesh.positions.col(tri[0]), b = mesh.positions.col(tri[1]), c = mesh.positions.col(tri[2]);
    if ((b - a).cross(c - a).dot(a) >= 0) continue;
    front.triangles.push_back(t);
    for (int k = 0; k < 3; ++k) front.edges.insert(edge_key(tri[k], tri[(k + 1) % 3]));
  }
  return front;
}

// Of a mesh made by midpoint subdivision, the level whose edges are drawn: the finest whose edges
// are at least kMinEdgePx long in the picture (their median), so that a dense mesh in a small photo
// shows its lines, not a wash of them.
constexpr double kMinEdgePx = 6;
constexpr int kMaxCoarserLevels = 4;

int drawn_level(const blend::Mesh& mesh, const std::vector<cv::Point2d>& pixels, const FrontFaces& front) {
  const int available = internal::subdivision_levels(mesh.triangles, kMaxCoarserLevels);
  if (available == 0 || front.triangles.empty()) return 0;
  std::vector<double> lengths;
  for (int t : front.triangles) lengths.push_back(cv::norm(pixels[mesh.triangles(0, t)] - pixels[mesh.triangles(1, t)]));
  std::nth_element(lengths.begin(), lengths.begin() + std::ptrdiff_t(lengths.size() / 2), lengths.end());
  double edge_px = lengths[lengths.size() / 2];
  int level = 0;
  while (level < available && edge_px < kMinEdgePx) ++level, edge_px *= 2;
  return level;
}

cv::Mat interior_edge_mask(cv::Size size, const blend::Mesh& mesh, const std::vector<cv::Point2d>& pixels,
                           const FrontFaces& front) {
  const std::vector<std::uint8_t> drawn = internal::coarse_edge_bits(mesh.triangles, drawn_level(mesh, pixels, front));
  cv::Mat mask = cv::Mat::zeros(size, CV_8U);
  for (int t : front.triangles)
    for (int k = 0; k < 3; ++k)
      if (drawn[std::size_t(t)] & (1 << k))
        cv::line(mask, fixed(pixels[mesh.triangles(k, t)]), fixed(pixels[mesh.triangles((k + 1) % 3, t)]), 255, 1,
                 cv::LINE_AA, kShift);
  return mask;
}

// The open boundaries' edges that a front-facing triangle runs.
cv::Mat boundary_edge_mask(cv::Size size, const blend::Mesh& mesh, const std::vector<cv::Point2d>& pixels,
                           const FrontFaces& front) {
  cv::Mat mask = cv::Mat::zeros(size, CV_8U);
  std::vector<std::vector<int>> loops;
  try {
    loops = boundary_loops(mesh.triangles);
  } catch (const Error&) {
    return mask;  // not a manifold with boundary: a picture without the stronger boundary lines
  }
  for (const std::vector<int>& loop : loops)
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const int from = loop[i], to = loop[(i + 1) % loop.size()];
      if (front.edges.count(edge_key(from, to)))
        cv::line(mask, fixed(pixels[from]), fixed(pixels[to]), 255, 1, cv::LINE_AA, kShift);
    }
  return mask;
}

void draw_wireframe(cv::Mat& out, const blend::Mesh& mesh, const CameraModel& camera) {
  const std::string problem = mesh.validate();
  require(problem.empty(), kFitPicture, "the mesh " + problem);
  require(camera.validate().empty(), kFitPicture, "the camera: " + camera.validate());
  require(camera.width() == out.cols && camera.height() == out.rows, kFitPicture,
          "the camera is " + std::to_string(camera.width()) + "x" + std::to_string(camera.height()) + ", the photo " +
              std::to_string(out.cols) + "x" + std::to_string(out.rows));
  const std::vector<cv::Point2d> pixels = vertex_pixels(mesh.positions, camera);
  const FrontFaces front = front_faces(mesh, pixels);
  blend_in(out, interior_edge_mask(out.size(), mesh, pixels, front), kWireframeEdgeColour, kWireframeEdgeOpacity);
  blend_in(out, boundary_edge_mask(out.size(), mesh, pixels, front), kWireframeBoundaryColour,
           kWireframeBoundaryOpacity);
}

void check_landmarks(const std::vector<cv::Point2d>& landmarks, const std::vector<bool>& from_operator) {
  require(landmarks.size() == std::size_t(kIbugPoints), kFitPicture,
          std::to_string(landmarks.size()) + " landmarks, not " + std::to_string(kIbugPoints));
  require(from_operator.size() == landmarks.size(), kFitPicture,
          std::to_string(from_operator.size()) + " landmark sources for " + std::to_string(landmarks.size()) + " landmarks");
  // Far beyond any photo, a point would overflow the drawing's fixed-point coordinates.
  constexpr double kMaxPixel = 1e5;
  for (std::size_t i = 0; i < landmarks.size(); ++i)
    require(std::abs(landmarks[i].x) < kMaxPixel && std::abs(landmarks[i].y) < kMaxPixel, kFitPicture,
            "landmark " + std::to_string(i) + " is not finite or far outside the photo");
}

// ---- the registered depth

constexpr double kLowPercentile = 0.02, kHighPercentile = 0.98, kMinSpanM = 0.001;
// A face spans about 10 cm from the nose tip to the ears; the neck and shoulders below it, which
// the scan often covers too, would squeeze the face into a few colours.
constexpr double kMaxSpanM = 0.1;

// The 8-bit level of a depth on the colour map, so that TURBO paints the nearest skin (the nose)
// red and the farthest blue; beyond the range clamped to its ends. TURBO's own ends are near black
// (as the pixels without depth are), so the range spans the levels between them.
constexpr double kFarLevel = 24, kNearLevel = 224;
std::uint8_t depth_level(double z, const DepthRange& range) {
  const double t = std::clamp((range.far_m - z) / (range.far_m - range.near_m), 0.0, 1.0);
  return cv::saturate_cast<std::uint8_t>(kFarLevel + t * (kNearLevel - kFarLevel));
}

// Diagonal stripes two pixels wide every six: dense enough to mark a hole of a few pixels, sparse
// enough to leave its colours readable.
bool on_hatch(int x, int y) { return (x + y) % 6 < 2; }

cv::Mat filled_hatch(const cv::Mat& filled) {
  cv::Mat hatch = cv::Mat::zeros(filled.size(), CV_8U);
  for (int y = 0; y < filled.rows; ++y)
    for (int x = 0; x < filled.cols; ++x)
      if (filled.at<std::uint8_t>(y, x) != 0 && on_hatch(x, y)) hatch.at<std::uint8_t>(y, x) = 255;
  return hatch;
}

// The colour scale in the bottom-left corner: a strip from near (red) to far (blue) on a dark
// box, its ends labelled in millimetres; "no depth" when the map has none.
void draw_depth_scale(cv::Mat& out, const DepthRange& range) {
  const int strip_w = std::clamp(out.cols / 3, 40, 240), strip_h = std::max(4, out.rows / 64);
  const int text_h = std::max(10, out.rows / 24), pad = 3;
  const cv::Rect box(pad, out.rows - pad - (strip_h + text_h + 3 * pad), strip_w + 2 * pad, strip_h + text_h + 3 * pad);
  if (box.x < 0 || box.y < 0 || box.br().x > out.cols) return;  // a map too small to hold it
  cv::Mat under_scale = out(box);
  blend_in(under_scale, cv::Mat(box.size(), CV_8U, cv::Scalar(255)), cv::Scalar(0, 0, 0), 0.6);
  const cv::Rect strip(box.x + pad, box.y + pad, strip_w, strip_h);
  const cv::Rect labels(box.x + pad, strip.br().y + pad, strip_w, text_h);
  const cv::Scalar text_colour(235, 235, 235);
  if (range.empty()) {
    put_label(out, "no depth", labels, text_colour);
    return;
  }
  cv::Mat levels(1, strip_w, CV_8U);
  for (int x = 0; x < strip_w; ++x)
    levels.at<std::uint8_t>(0, x) = depth_level(range.near_m + (range.far_m - range.near_m) * x / (strip_w - 1), range);
  cv::Mat colours;
  cv::applyColorMap(levels, colours, cv::COLORMAP_TURBO);
  cv::resize(colours, out(strip), strip.size(), 0, 0, cv::INTER_NEAREST);
  const std::string near_text = std::to_string(int(std::lround(range.near_m * 1000)));
  const std::string far_text = std::to_string(int(std::lround(range.far_m * 1000))) + " mm";
  put_label(out, near_text, cv::Rect(labels.x, labels.y, labels.width / 2, labels.height), text_colour);
  put_label(out, far_text, cv::Rect(labels.x + labels.width / 2, labels.y, labels.width / 2, labels.height), text_colour,
            Align::right);
}

// ---- the textures side by side

// Texture i as its tile: tinted where its state says the photo did not see it, then scaled.
cv::Mat texture_tile(const std::string& name, const cv::Mat& texture, const cv::Mat& state, int tile_px) {
  const std::string what = "texture '" + name + "'";
  cv::Mat bgr = drawable_copy(texture, kTextureSheet, what);
  require(bgr.rows == bgr.cols, kTextureSheet, what + " is " + std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) + ", not square");
  if (!state.empty()) {
    require(state.type() == CV_8UC1 && state.size() == bgr.size(), kTextureSheet,
            "the state of " + what + " is not CV_8U of the texture's size");
    const cv::Mat unseen = (state != std::uint8_t(TexelState::seen)) & (state != std::uint8_t(TexelState::no_surface));
    blend_in(bgr, unseen, kUnseenTexelTint, kUnseenTexelOpacity);
  }
  cv::Mat tile;
  cv::resize(bgr, tile, cv::Size(tile_px, tile_px), 0, 0, bgr.cols > tile_px ? cv::INTER_AREA : cv::INTER_LINEAR);
  return tile;
}

}  // namespace

cv::Mat draw_fit_over_photo(const cv::Mat& photo, const std::vector<cv::Point2d>& landmarks,
                            const std::vector<bool>& from_operator, const blend::Mesh& mesh, const CameraModel& camera) {
  cv::Mat out = drawable_copy(photo, kFitPicture, "the photo");
  check_landmarks(landmarks, from_operator);
  if (mesh.vertex_count() > 0) draw_wireframe(out, mesh, camera);
  draw_landmark_points(out, landmarks, from_operator);
  return out;
}

DepthRange robust_depth_range(const cv::Mat& depth) {
  std::vector<float> finite;
  finite.reserve(depth.total());
  for (int y = 0; y < depth.rows; ++y)
    for (const float* z = depth.ptr<float>(y); z != depth.ptr<float>(y) + depth.cols; ++z)
      if (std::isfinite(*z)) finite.push_back(*z);
  if (finite.empty()) return {};
  auto percentile = [&finite](double p) {
    const auto at = finite.begin() + std::ptrdiff_t(std::lround(p * double(finite.size() - 1)));
    std::nth_element(finite.begin(), at, finite.end());
    return double(*at);
  };
  DepthRange range{percentile(kLowPercentile), percentile(kHighPercentile)};
  range.far_m = std::min(range.far_m, range.near_m + kMaxSpanM);
  if (range.far_m - range.near_m < kMinSpanM) {
    const double middle = (range.near_m + range.far_m) / 2;
    range = {middle - kMinSpanM / 2, middle + kMinSpanM / 2};
  }
  return range;
}

cv::Mat draw_registered_depth(const cv::Mat& depth, const cv::Mat& filled) {
  require(!depth.empty(), kDepthPicture, "the depth map is empty");
  require(depth.type() == CV_32FC1, kDepthPicture, "the depth map is not CV_32F with one channel");
  require(filled.empty() || (filled.type() == CV_8UC1 && filled.size() == depth.size()), kDepthPicture,
          "the filled mask is not CV_8U of the depth map's size");
  const DepthRange range = robust_depth_range(depth);
  cv::Mat levels(depth.size(), CV_8U, cv::Scalar(0)), out;
  cv::Mat none(depth.size(), CV_8U, cv::Scalar(0));
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x) {
      const float z = depth.at<float>(y, x);
      if (std::isfinite(z)) levels.at<std::uint8_t>(y, x) = depth_level(z, range);
      else none.at<std::uint8_t>(y, x) = 255;
    }
  cv::applyColorMap(levels, out, cv::COLORMAP_TURBO);
  out.setTo(cv::Scalar(0, 0, 0), none);
  if (!filled.empty()) blend_in(out, filled_hatch(filled), cv::Scalar(255, 255, 255), 0.7);
  draw_depth_scale(out, range);
  return out;
}

int TextureSheetLayout::label_px() const { return std::max(14, tile_px / 12); }

cv::Rect TextureSheetLayout::tile(int index) const {
  const int column = index % columns, row = index / columns;
  return {kMarginPx + column * (tile_px + kMarginPx), kMarginPx + row * (label_px() + tile_px + kMarginPx) + label_px(),
          tile_px, tile_px};
}

cv::Rect TextureSheetLayout::label(int index) const {
  const cv::Rect t = tile(index);
  return {t.x, t.y - label_px(), tile_px, label_px()};
}

cv::Size TextureSheetLayout::size() const {
  return {kMarginPx + columns * (tile_px + kMarginPx), kMarginPx + rows * (label_px() + tile_px + kMarginPx)};
}

TextureSheetLayout texture_sheet_layout(int count, int tile_px) {
  if (tile_px < 32 || tile_px > 4096)
    throw Error(ErrorKind::usage, kTextureSheet, "tile size " + std::to_string(tile_px) + " px is not in [32, 4096]");
  require(count > 0, kTextureSheet, "no textures");
  TextureSheetLayout layout;
  layout.count = count;
  layout.tile_px = tile_px;
  layout.columns = int(std::ceil(std::sqrt(double(count)) - 1e-9));
  layout.rows = (count + layout.columns - 1) / layout.columns;
  return layout;
}

cv::Mat draw_textures_side_by_side(const std::vector<std::string>& names, const std::vector<cv::Mat>& textures,
                                   const std::vector<cv::Mat>& states, int tile_px) {
  require(names.size() == textures.size(), kTextureSheet,
          std::to_string(names.size()) + " names for " + std::to_string(textures.size()) + " textures");
  require(states.empty() || states.size() == textures.size(), kTextureSheet,
          std::to_string(states.size()) + " state images for " + std::to_string(textures.size()) + " textures");
  const TextureSheetLayout layout = texture_sheet_layout(int(textures.size()), tile_px);
  cv::Mat out(layout.size(), CV_8UC3, cv::Scalar(40, 40, 40));
  for (int i = 0; i < layout.count; ++i) {
    const std::size_t k = std::size_t(i);
    texture_tile(names[k], textures[k], states.empty() ? cv::Mat() : states[k], tile_px).copyTo(out(layout.tile(i)));
    put_label(out, names[k], layout.label(i), cv::Scalar(235, 235, 235));
  }
  return out;
}

}  // namespace facecap::fusion
