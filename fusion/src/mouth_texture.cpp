#include "mouth_texture.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace facecap::fusion {
namespace {

// Where each region lies in the atlas (uv): a small margin keeps bilinear lookups inside it.
constexpr double kLow = 0.02, kSpan = 0.46;
constexpr double kCavityRight = 0.40, kTongueLeft = 0.42, kTongueRight = 0.48;  // u

// Adult tooth widths from the midline, millimetres (central incisor to molars), upper and lower.
constexpr std::array<double, 7> kUpperWidths{8.5, 6.5, 7.5, 7.0, 6.5, 10.0, 9.0};
constexpr std::array<double, 7> kLowerWidths{5.3, 5.9, 6.9, 7.0, 7.2, 11.0, 10.5};

// BGR.
const cv::Vec3f kEnamel(200, 222, 236), kCervical(170, 200, 222), kEdge(200, 206, 212), kGum(120, 112, 200);
const cv::Vec3f kCavityLips(55, 45, 125), kCavityMiddle(30, 22, 70), kCavityBack(10, 7, 14);
const cv::Vec3f kTongueTip(95, 95, 190), kTongueBack(35, 30, 85);

double strip_v(const std::array<double, 3>& rows, int r, double v0) {
  const auto [lo, hi] = std::minmax({rows[0], rows[1], rows[2]});
  return v0 + kSpan * (rows[static_cast<std::size_t>(r)] - lo) / (hi - lo);
}

void strip_layout(const std::vector<double>& arc, const std::array<double, 3>& rows, double v0, int first, int columns,
                  blend::Mesh* mesh, std::vector<Eigen::Vector3i>* tris) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c <= columns; ++c) {
      mesh->uvs.col(first + r * (columns + 1) + c) =
          Eigen::Vector2f(static_cast<float>(0.5 + kLow + kSpan * arc[static_cast<std::size_t>(c)] / arc.back()),
                          static_cast<float>(strip_v(rows, r, v0)));
    }
  }
  for (int r = 0; r < 2; ++r) {
    for (int c = 0; c < columns; ++c) {
      const int a = first + r * (columns + 1) + c, b = a + columns + 1;
      tris->emplace_back(a, b, b + 1);
      tris->emplace_back(a, b + 1, a + 1);
    }
  }
}

cv::Vec3f mix(const cv::Vec3f& a, const cv::Vec3f& b, double t) {
  const float f = static_cast<float>(std::clamp(t, 0.0, 1.0));
  return (1 - f) * a + f * b;
}

// A texel of a teeth strip at `along` millimetres from the midline (signed), `down` metres in the
// mouth frame; the gum lies on the root's side of the gum line, scalloped between the teeth.
cv::Vec3f tooth_colour(const std::array<double, 7>& widths, double along_mm, double half_mm, double down,
                       const std::array<double, 3>& rows_root_gum_edge) {
  double p = std::abs(along_mm);
  std::size_t i = 0;
  while (i + 1 < widths.size() && p > widths[i]) p -= widths[i++];
  const double q = std::clamp(p / widths[i], 0.0, 1.0);
  const double root = rows_root_gum_edge[0], gum_line = rows_root_gum_edge[1], edge = rows_root_gum_edge[2];
  const double towards_edge = edge > root ? 1.0 : -1.0;  // the direction of `down` from root to edge
  const double papilla = 0.0012 * (1 - std::sin(std::numbers::pi * q));
  const double from_gum = (down - gum_line) * towards_edge - papilla;  // > 0 on the enamel
  cv::Vec3f c;
  if (from_gum < 0) {
    c = kGum;
  } else {
    const double height = std::abs(edge - gum_line);
    const double t = from_gum / height;  // 0 at the gum, 1 at the edge
    c = t < 0.35 ? mix(kCervical, kEnamel, t / 0.35) : mix(kEnamel, kEdge, (t - 0.8) / 0.2);
    if (std::min(q, 1 - q) * widths[i] < 0.3) c *= 0.45f;  // the gap between two teeth
  }
  const double side = std::min(1.0, std::abs(along_mm) / half_mm);
  return c * static_cast<float>(0.92 * (1 - 0.5 * side * side));  // darker towards the back
}

void draw_strip(const std::vector<double>& arc, const std::array<double, 3>& rows, const std::array<double, 7>& widths,
                double v0, cv::Mat* out) {
  const int n = out->rows;
  const double length_mm = arc.back() * 1000;
  const auto [lo, hi] = std::minmax({rows[0], rows[1], rows[2]});
  for (int y = static_cast<int>(v0 * n) - 2; y < static_cast<int>((v0 + kSpan) * n) + 2; ++y) {
    if (y < 0 || y >= n) continue;
    const double v = (y + 0.5) / n;
    const double down = lo + std::clamp((v - v0) / kSpan, 0.0, 1.0) * (hi - lo);
    for (int x = n / 2; x < n; ++x) {
      const double a = std::clamp(((x + 0.5) / n - 0.5 - kLow) / kSpan, 0.0, 1.0);
      out->at<cv::Vec3b>(y, x) = tooth_colour(widths, (a - 0.5) * length_mm, length_mm / 2, down, rows);
    }
  }
}

// The tongue's grid: u across it within its column of the atlas, v from the tip to the back.
void tongue_layout(const MouthAtlas& atlas, int first, blend::Mesh* mesh, std::vector<Eigen::Vector3i>* tris) {
  const int cols = atlas.tongue_columns, rows = atlas.tongue_rows;
  for (int r = 0; r <= rows; ++r) {
    for (int c = 0; c <= cols; ++c) {
      mesh->uvs.col(first + r * (cols + 1) + c) = Eigen::Vector2f(static_cast<float>(kTongueLeft + (kTongueRight - kTongueLeft) * c / cols),
                                                                  static_cast<float>(kLow + 2 * kSpan * r / rows));
    }
  }
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const int a = first + r * (cols + 1) + c, b = a + cols + 1;
      tris->emplace_back(a, b, b + 1);
      tris->emplace_back(a, b + 1, a + 1);
    }
  }
}

}  // namespace

void mouth_mesh_layout(const MouthAtlas& atlas, blend::Mesh* mesh) {
  const int ring = atlas.margin_vertices + 1;
  const int cavity = atlas.cavity_rings * ring + 1;
  const int strip = 3 * (atlas.strip_columns + 1);
  mesh->uvs.resize(2, cavity + 2 * strip + (atlas.tongue_rows + 1) * (atlas.tongue_columns + 1));
  std::vector<Eigen::Vector3i> tris;
  for (int k = 0; k < atlas.cavity_rings; ++k) {
    for (int c = 0; c < ring; ++c) {
      mesh->uvs.col(k * ring + c) = Eigen::Vector2f(static_cast<float>(kLow + (kCavityRight - kLow) * c / atlas.margin_vertices),
                                                    static_cast<float>(kLow + 2 * kSpan * k / atlas.cavity_rings));
    }
  }
  const int back = cavity - 1;
  mesh->uvs.col(back) = Eigen::Vector2f(static_cast<float>(kCavityRight / 2), static_cast<float>(kLow + 2 * kSpan));
  for (int k = 0; k + 1 < atlas.cavity_rings; ++k) {
    for (int c = 0; c < atlas.margin_vertices; ++c) {
      const int a = k * ring + c, b = a + ring;
      tris.emplace_back(a, b, b + 1);
      tris.emplace_back(a, b + 1, a + 1);
    }
  }
  for (int c = 0; c < atlas.margin_vertices; ++c) {
    const int a = (atlas.cavity_rings - 1) * ring + c;
    tris.emplace_back(a, back, a + 1);
  }
  strip_layout(atlas.upper_arc, atlas.upper_rows, kLow, cavity, atlas.strip_columns, mesh, &tris);
  strip_layout(atlas.lower_arc, atlas.lower_rows, 0.5 + kLow, cavity + strip, atlas.strip_columns, mesh, &tris);
  tongue_layout(atlas, cavity + 2 * strip, mesh, &tris);
  mesh->triangles.resize(3, static_cast<Eigen::Index>(tris.size()));
  for (std::size_t t = 0; t < tris.size(); ++t) mesh->triangles.col(static_cast<Eigen::Index>(t)) = tris[t];
}

cv::Mat draw_mouth_texture(const MouthAtlas& atlas, int size) {
  cv::Mat out(size, size, CV_8UC3, cv::Scalar(kCavityBack[0], kCavityBack[1], kCavityBack[2]));
  for (int y = 0; y < size; ++y) {
    const double depth = ((y + 0.5) / size - kLow) / (2 * kSpan);  // 0 at the lips, 1 at the back
    const cv::Vec3f c = depth < 0.25 ? mix(kCavityLips, kCavityMiddle, depth / 0.25) : mix(kCavityMiddle, kCavityBack, (depth - 0.25) / 0.75);
    for (int x = 0; x < size / 2; ++x) out.at<cv::Vec3b>(y, x) = c;
    // The tongue's column, lighter at the tip, with a darker groove down its middle.
    const cv::Vec3f tongue = mix(kTongueTip, kTongueBack, depth);
    for (int x = static_cast<int>(kTongueLeft * size) - 2; x < static_cast<int>(kTongueRight * size) + 2; ++x) {
      const double across = std::abs(((x + 0.5) / size - kTongueLeft) / (kTongueRight - kTongueLeft) * 2 - 1);
      out.at<cv::Vec3b>(y, x) = tongue * static_cast<float>(0.8 + 0.2 * std::min(1.0, across * 4));
    }
  }
  draw_strip(atlas.upper_arc, atlas.upper_rows, kUpperWidths, kLow, &out);
  draw_strip(atlas.lower_arc, atlas.lower_rows, kLowerWidths, 0.5 + kLow, &out);
  return out;
}

}  // namespace facecap::fusion
