#include "wireframe_regions.h"

#include <algorithm>
#include <cmath>

#include "polygon_2d.h"

namespace facecap::fusion::tools {
namespace {

using Point = Eigen::Vector2f;  // frontal: x towards the subject's left, y down (metres)

// The distances the rules use (docs/formats.md): margins about the size of one canonical edge.
constexpr float kLipMargin = 0.003f;
constexpr float kBrowHalfWidth = 0.007f;
constexpr float kNoseTopHalfWidth = 0.012f;
constexpr float kNoseTopMargin = 0.003f;
constexpr float kNoseBottomMargin = 0.0025f;
constexpr float kChinBeyondMouthCorner = 0.005f;
constexpr float kRigidForeheadAboveBrows = 0.005f;

struct Landmarks {
  std::array<Point, 68> p;
  Point operator[](int i) const { return p[static_cast<std::size_t>(i)]; }
  std::vector<Point> range(int first, int last) const { return {p.begin() + first, p.begin() + last + 1}; }
};

Landmarks landmarks_of(const blend::Mesh& mesh, const std::array<int, 68>& ibug68) {
  Landmarks l;
  for (std::size_t i = 0; i < 68; ++i) l.p[i] = mesh.positions.col(ibug68[i]).head<2>();
  return l;
}

float distance_to_segment(const Point& p, const Point& a, const Point& b) {
  const Point ab = b - a;
  const float t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0f, 1.0f);
  return (p - (a + t * ab)).norm();
}

float distance_to_polyline(const Point& p, const std::vector<Point>& line, bool closed) {
  float best = INFINITY;
  const std::size_t n = line.size();
  for (std::size_t i = 0; i + 1 < n + (closed ? 1 : 0); ++i) best = std::min(best, distance_to_segment(p, line[i], line[(i + 1) % n]));
  return best;
}

// An ellipse about the eye's six landmarks: 1.5 eye widths across, 0.9 high, so it holds both lids.
bool in_eye(const Point& p, const std::vector<Point>& eye) {
  Point centre = Point::Zero();
  for (const Point& q : eye) centre += q / static_cast<float>(eye.size());
  const float width = (eye[3] - eye[0]).norm();
  const Point d = p - centre;
  const float a = 0.75f * width, b = 0.45f * width;
  return (d.x() * d.x()) / (a * a) + (d.y() * d.y()) / (b * b) <= 1.0f;
}

// The nose: from just below the nasion (point 27) to just below the subnasale (33); its half width
// grows from kNoseTopHalfWidth at the nasion to 1.8 times the nostrils' (31, 35) at their height.
bool in_nose(const Point& p, const Landmarks& l) {
  const float top = l[27].y() + kNoseTopMargin, bottom = l[33].y() + kNoseBottomMargin;
  if (p.y() < top || p.y() > bottom) return false;
  const float wing = 1.8f * 0.5f * std::abs(l[35].x() - l[31].x());
  const float t = std::clamp((p.y() - l[27].y()) / (l[31].y() - l[27].y()), 0.0f, 1.0f);
  return std::abs(p.x()) <= kNoseTopHalfWidth + t * (wing - kNoseTopHalfWidth);
}

FaceRegion region_of(const Point& p, const Landmarks& l) {
  const bool left = p.x() > 0;
  const std::vector<Point> lips = l.range(48, 59);
  if (inside_polygon(p, lips) || distance_to_polyline(p, lips, true) <= kLipMargin) return FaceRegion::mouth;
  if (in_eye(p, l.range(36, 41))) return FaceRegion::eye_right;
  if (in_eye(p, l.range(42, 47))) return FaceRegion::eye_left;
  if (distance_to_polyline(p, l.range(17, 21), false) <= kBrowHalfWidth) return FaceRegion::brow_right;
  if (distance_to_polyline(p, l.range(22, 26), false) <= kBrowHalfWidth) return FaceRegion::brow_left;
  if (in_nose(p, l)) return FaceRegion::nose;
  if (p.y() < l[27].y() + kNoseTopMargin) return FaceRegion::forehead;
  if (p.y() > l[57].y() && std::abs(p.x()) <= std::abs(l[54].x()) + kChinBeyondMouthCorner) return FaceRegion::chin;
  if (p.y() > l[48].y()) return FaceRegion::jaw;
  return left ? FaceRegion::cheek_left : FaceRegion::cheek_right;
}

}  // namespace

std::vector<FaceRegion> assign_regions(const blend::Mesh& mesh, const std::array<int, 68>& ibug68) {
  const Landmarks l = landmarks_of(mesh, ibug68);
  std::vector<FaceRegion> regions;
  for (int v = 0; v < mesh.vertex_count(); ++v) regions.push_back(region_of(mesh.positions.col(v).head<2>(), l));
  return regions;
}

std::map<std::string, std::vector<int>> rigid_regions(const blend::Mesh& mesh, const std::array<int, 68>& ibug68,
                                                      const std::vector<FaceRegion>& regions) {
  const Landmarks l = landmarks_of(mesh, ibug68);
  float brow_top = INFINITY;
  for (const Point& q : l.range(17, 26)) brow_top = std::min(brow_top, q.y());
  const float outer = std::abs(l[17].x());
  std::map<std::string, std::vector<int>> out;
  for (int v = 0; v < mesh.vertex_count(); ++v) {
    const Point p = mesh.positions.col(v).head<2>();
    const FaceRegion r = regions[static_cast<std::size_t>(v)];
    if (r == FaceRegion::forehead && p.y() < brow_top - kRigidForeheadAboveBrows && std::abs(p.x()) <= outer)
      out["forehead"].push_back(v);
    if (r == FaceRegion::nose && p.y() <= l[29].y()) out["nose_bridge"].push_back(v);
  }
  return out;
}

}  // namespace facecap::fusion::tools
