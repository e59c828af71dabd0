#pragma once
// The mouth interior's texture atlas and the uvs and triangles that address it (mouth_interior.h
// describes the layout): the cavity's rings in the left half, the teeth strips in the right half.

#include <array>
#include <vector>

#include <opencv2/core.hpp>

#include "facecap/blend/mesh.h"

namespace facecap::fusion {

inline constexpr int kMouthTongueColumns = 8, kMouthTongueRows = 6;

struct MouthAtlas {
  int cavity_rings;    // rings of (margin_vertices + 1) vertices, then one back point
  int margin_vertices;
  int strip_columns;   // each strip: 3 rows of (strip_columns + 1) vertices
  int tongue_columns, tongue_rows;  // the tongue: (rows + 1) x (columns + 1) vertices, after the strips
  std::vector<double> upper_arc, lower_arc;  // arc length along each strip's edge at each column (m)
  std::array<double, 3> upper_rows, lower_rows;  // each strip's rows, in vertex order (m, down positive)
};

// Fills `mesh->uvs` and `mesh->triangles` for the vertex layout above (positions already set).
void mouth_mesh_layout(const MouthAtlas& atlas, blend::Mesh* mesh);

// The atlas, `size` texels square, CV_8UC3 (BGR). Deterministic.
cv::Mat draw_mouth_texture(const MouthAtlas& atlas, int size);

}  // namespace facecap::fusion
