// Geometry blending against v = v_n + sum_i R_i (v_i - v_n), recomputed here in double, on the
// virtual rig's ground-truth model with its visemes (the subject's coarse mesh, 26 targets; the
// textures play no part). Tolerance 1e-6 m: float rounding of positions near 0.7 m (the subject's
// distance) over a few weighted targets.
#include <gtest/gtest.h>

#include "facecap/blend/geometry.h"
#include "facecap/blend/model.h"
#include "facecap/core/error.h"
#include "truth_model_cache.h"

namespace facecap::blend {
namespace {

const Model& truth() { return test::cached_truth_model(test::kSmallTextureSize); }

TEST(Geometry, BlendMatchesTheFormulaForBaseFacesAndVisemes) {
  const Model& model = truth();
  ASSERT_EQ(model.targets.size(), 26u);  // the eleven base faces and the fifteen visemes
  const GeometryBlender blender(model);
  std::vector<float> w(model.targets.size(), 0.0f);
  w[static_cast<std::size_t>(model.find("brow_raise"))] = 0.7f;
  w[static_cast<std::size_t>(model.find("mouth_open_wide"))] = 0.35f;
  w[static_cast<std::size_t>(model.find("viseme_aa"))] = 1.0f;
  const Mesh mesh = blender.blend(w);
  double worst = 0;
  for (int v = 0; v < mesh.vertex_count(); ++v) {
    Eigen::Vector3d expected = model.neutral.positions.col(v).cast<double>();
    for (std::size_t i = 0; i < w.size(); ++i) {
      expected += w[i] * (model.targets[i].positions.col(v).cast<double>() - model.neutral.positions.col(v).cast<double>());
    }
    worst = std::max(worst, (mesh.positions.col(v).cast<double>() - expected).norm());
  }
  EXPECT_LT(worst, 1e-6);
  // The blend really moved something (the weighted targets differ from the neutral by millimetres).
  EXPECT_GT((mesh.positions - model.neutral.positions).colwise().norm().maxCoeff(), 0.005f);
}

TEST(Geometry, NormalsAreRecomputedFromTheBlendedShape) {
  const Model& model = truth();
  const GeometryBlender blender(model);
  std::vector<float> w(model.targets.size(), 0.0f);
  w[static_cast<std::size_t>(model.find("mouth_open_wide"))] = 1.0f;
  const Mesh mesh = blender.blend(w);
  Eigen::Matrix3Xf expected;
  compute_normals(mesh.positions, mesh.triangles, &expected);
  EXPECT_LT((mesh.normals - expected).cwiseAbs().maxCoeff(), 1e-6f);
  // And they are not the neutral's where the jaw moved.
  const Mesh neutral = model.neutral_mesh();
  EXPECT_GT((mesh.normals - neutral.normals).colwise().norm().maxCoeff(), 0.05f);
  // Unit length (every vertex of the subject's coarse mesh is on a triangle).
  EXPECT_NEAR(mesh.normals.colwise().norm().minCoeff(), 1.0f, 1e-4f);
}

TEST(Geometry, ZeroWeightsGiveTheNeutralAndOneGivesTheTarget) {
  const Model& model = truth();
  const GeometryBlender blender(model);
  std::vector<float> w(model.targets.size(), 0.0f);
  Eigen::Matrix3Xf out;
  blender.blend_positions(w, &out);
  EXPECT_EQ((out - model.neutral.positions).cwiseAbs().maxCoeff(), 0.0f);
  const int i = model.find("cheek_raise");
  w[static_cast<std::size_t>(i)] = 1.0f;
  blender.blend_positions(w, &out);
  EXPECT_LT((out - model.targets[static_cast<std::size_t>(i)].positions).cwiseAbs().maxCoeff(), 1e-6f);
}

TEST(Geometry, WeightsOutsideZeroOneAreRefusedNotClamped) {
  const Model& model = truth();
  const GeometryBlender blender(model);
  Eigen::Matrix3Xf out;
  for (float bad : {-0.001f, 1.5f, std::numeric_limits<float>::infinity(), std::nanf("")}) {
    std::vector<float> w(model.targets.size(), 0.0f);
    w[0] = bad;
    try {
      blender.blend_positions(w, &out);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::usage);
    }
  }
  std::vector<float> too_few(model.targets.size() - 1, 0.0f);
  EXPECT_THROW(blender.blend_positions(too_few, &out), Error);
}

}  // namespace
}  // namespace facecap::blend
