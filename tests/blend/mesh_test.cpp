// Midpoint subdivision (blend/mesh.h): the layout the virtual subject's coarse and fine levels
// rely on, and the geometry it promises.
#include <gtest/gtest.h>

#include <array>

#include "facecap/blend/mesh.h"

namespace facecap::blend {
namespace {

// Two triangles sharing the edge 1-2, bent along it (not planar), with distinct uvs.
Mesh bent_quad() {
  Mesh m;
  m.positions.resize(3, 4);
  m.positions << 0, 1, 0, 1.2f,  //
      0, 0, 1, 0.9f,             //
      0, 0.1f, 0.2f, 0.7f;
  m.uvs.resize(2, 4);
  m.uvs << 0, 1, 0, 1, 0, 0, 1, 1;
  m.triangles.resize(3, 2);
  m.triangles << 0, 1, 1, 3, 2, 2;
  return m;
}

// Where each corner of the four fine triangles of one coarse triangle lies on it, in barycentric
// coordinates of the coarse corners (the order mesh.h documents).
constexpr std::array<std::array<std::array<float, 3>, 3>, 4> kFineCorners = {{
    {{{1, 0, 0}, {0.5f, 0.5f, 0}, {0.5f, 0, 0.5f}}},
    {{{0.5f, 0.5f, 0}, {0, 1, 0}, {0, 0.5f, 0.5f}}},
    {{{0.5f, 0, 0.5f}, {0, 0.5f, 0.5f}, {0, 0, 1}}},
    {{{0.5f, 0.5f, 0}, {0, 0.5f, 0.5f}, {0.5f, 0, 0.5f}}},
}};

TEST(MeshSubdivision, EachTriangleBecomesFourOnItsSurfaceInTheDocumentedOrder) {
  const Mesh coarse = bent_quad();
  const Mesh fine = subdivided(coarse);
  ASSERT_EQ(fine.validate(), "");
  // Four vertices plus five edge midpoints: the shared edge gets one midpoint, not two.
  ASSERT_EQ(fine.vertex_count(), 9);
  ASSERT_EQ(fine.triangle_count(), 8);
  EXPECT_EQ(fine.positions.leftCols(4), coarse.positions);  // the coarse vertices keep their indices
  for (int t = 0; t < coarse.triangle_count(); ++t)
    for (int k = 0; k < 4; ++k)
      for (int corner = 0; corner < 3; ++corner) {
        const std::array<float, 3>& b = kFineCorners[static_cast<std::size_t>(k)][static_cast<std::size_t>(corner)];
        Eigen::Vector3f p = Eigen::Vector3f::Zero();
        Eigen::Vector2f uv = Eigen::Vector2f::Zero();
        for (int i = 0; i < 3; ++i) {
          p += b[static_cast<std::size_t>(i)] * coarse.positions.col(coarse.triangles(i, t));
          uv += b[static_cast<std::size_t>(i)] * coarse.uvs.col(coarse.triangles(i, t));
        }
        const int v = fine.triangles(corner, 4 * t + k);
        // Midpoints of float coordinates: exact up to one rounding of the sum.
        EXPECT_LT((fine.positions.col(v) - p).norm(), 1e-6f) << "triangle " << t << " part " << k << " corner " << corner;
        EXPECT_LT((fine.uvs.col(v) - uv).norm(), 1e-6f) << "triangle " << t << " part " << k << " corner " << corner;
      }
  // The midpoints follow in the order the triangles reach their edges: 0-1, 1-2, 2-0, then 1-3, 3-2.
  EXPECT_EQ(fine.triangles.col(0), Eigen::Vector3i(0, 4, 6));
  EXPECT_EQ(fine.triangles.col(4), Eigen::Vector3i(1, 7, 5));
}

TEST(MeshSubdivision, RecomputesNormalsOnlyWhereTheMeshHasThem) {
  Mesh coarse = bent_quad();
  EXPECT_EQ(subdivided(coarse).normals.cols(), 0);
  compute_normals(coarse.positions, coarse.triangles, &coarse.normals);
  const Mesh fine = subdivided(coarse);
  Eigen::Matrix3Xf expected;
  compute_normals(fine.positions, fine.triangles, &expected);
  EXPECT_EQ(fine.normals, expected);
}

}  // namespace
}  // namespace facecap::blend
