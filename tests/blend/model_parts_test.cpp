// Parts of a model beside its face (blend/part.h): written under parts/, read back unchanged, in
// basefaces.glb as meshes of their own, blended with the face's weights, and refused when
// inconsistent. A model without parts is what every other model test writes.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "facecap/blend/geometry.h"
#include "facecap/blend/gltf.h"
#include "facecap/blend/model.h"
#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "facecap/core/image_io.h"
#include "blend_checks.h"
#include "test_support.h"
#include "truth_model_cache.h"

namespace facecap::blend {
namespace {
namespace fs = std::filesystem;

// A small tetrahedron in front of the face, moved by 1 mm per target index along x.
Part tetrahedron(const std::string& name, std::size_t targets) {
  Part p;
  p.name = name;
  p.mesh.positions.resize(3, 4);
  p.mesh.positions << 0, 0.01f, 0, 0,  //
      0, 0, 0.01f, 0,                   //
      0.6f, 0.6f, 0.6f, 0.61f;
  p.mesh.uvs.resize(2, 4);
  p.mesh.uvs << 0.1f, 0.9f, 0.1f, 0.5f, 0.1f, 0.1f, 0.9f, 0.5f;
  p.mesh.triangles.resize(3, 4);
  p.mesh.triangles << 0, 0, 0, 1, 2, 1, 3, 2, 1, 3, 2, 3;
  p.texture = cv::Mat(16, 16, CV_8UC3, cv::Scalar(30, 60, 90));
  p.texture(cv::Rect(0, 0, 8, 8)).setTo(cv::Scalar(200, 10, 10));
  for (std::size_t i = 0; i < targets; ++i) {
    Eigen::Matrix3Xf moved = p.mesh.positions;
    moved.row(0).array() += 0.001f * static_cast<float>(i + 1);
    p.target_positions.push_back(moved);
  }
  return p;
}

Model model_with_parts() {
  Model m = test::cached_truth_model(test::kSmallTextureSize, /*with_visemes=*/false);
  m.parts = {tetrahedron("eye_left", m.targets.size()), tetrahedron("mouth", m.targets.size())};
  return m;
}

ErrorKind read_error(const fs::path& dir, std::string* message) { return test::model_read_error(dir, message); }

TEST(ModelParts, RoundTripAndBasefacesGlbHoldThem) {
  test::ScratchDir dir("model-parts");
  const Model model = model_with_parts();
  write_model_dir(model, dir.path());
  EXPECT_TRUE(fs::exists(dir / "parts" / "mouth" / "brow_raise.obj"));
  const Model back = read_model_dir(dir.path());
  ASSERT_EQ(back.parts.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const Part& a = model.parts[i];
    const Part& b = back.parts[i];
    EXPECT_EQ(b.name, a.name);
    EXPECT_EQ(b.mesh.triangles, a.mesh.triangles);
    EXPECT_EQ((b.mesh.positions - a.mesh.positions).cwiseAbs().maxCoeff(), 0.0f);  // %.9g is exact
    EXPECT_LT((b.mesh.uvs - a.mesh.uvs).cwiseAbs().maxCoeff(), 1e-6f);
    EXPECT_EQ(cv::norm(b.texture, a.texture, cv::NORM_INF), 0.0);
    ASSERT_EQ(b.target_positions.size(), model.targets.size());
    for (std::size_t t = 0; t < model.targets.size(); ++t)
      EXPECT_EQ((b.target_positions[t] - a.target_positions[t]).cwiseAbs().maxCoeff(), 0.0f);
  }
  const auto j = nlohmann::json::parse(read_file(dir / "model.json"));
  EXPECT_EQ(j["parts"][1]["name"], "mouth");
  const GltfMesh g = read_glb_mesh(dir / "basefaces.glb");
  EXPECT_EQ(g.mesh_names, (std::vector<std::string>{model.subject.empty() ? "basefaces" : model.subject, "eye_left", "mouth"}));
  EXPECT_EQ(g.mesh.vertex_count(), model.topology.vertex_count());  // the face is still the first mesh
}

TEST(ModelParts, BlendMixesPartsWithTheFacesWeights) {
  const Model model = model_with_parts();
  const GeometryBlender blender(model);
  ASSERT_EQ(blender.part_count(), 2);
  std::vector<float> w(model.targets.size(), 0.0f);
  w[0] = 0.5f;  // target 0 moves the parts by 1 mm: half of it
  w[2] = 1.0f;  // target 2 by 3 mm
  const std::vector<Mesh> parts = blender.blend_parts(w);
  const Eigen::Matrix3Xf moved = parts[1].positions - model.parts[1].mesh.positions;
  EXPECT_NEAR(moved.row(0).maxCoeff(), 0.0035f, 1e-6f);
  EXPECT_NEAR(moved.row(0).minCoeff(), 0.0035f, 1e-6f);
  EXPECT_LT(moved.bottomRows(2).cwiseAbs().maxCoeff(), 1e-7f);
  EXPECT_EQ(parts[1].normals.cols(), 4);
}

TEST(ModelParts, InconsistentPartsAreRefused) {
  Model missing_placement = model_with_parts();
  missing_placement.parts[1].target_positions.pop_back();
  EXPECT_NE(missing_placement.validate().find("part 'mouth' has"), std::string::npos) << missing_placement.validate();
  Model twice = model_with_parts();
  twice.parts[1].name = "eye_left";
  EXPECT_NE(twice.validate().find("twice"), std::string::npos);
  Model no_texture = model_with_parts();
  no_texture.parts[0].texture = cv::Mat();
  EXPECT_NE(no_texture.validate().find("texture"), std::string::npos);
  test::ScratchDir refused("model-parts-refused");
  EXPECT_THROW(write_model_dir(missing_placement, refused.path()), Error);  // the writer refuses what the reader would
  EXPECT_FALSE(fs::exists(refused / "model.json"));

  test::ScratchDir dir("model-parts-damaged");
  write_model_dir(model_with_parts(), dir.path());
  const std::string manifest = read_file(dir / "model.json");
  const std::string placement = read_file(dir / "parts" / "mouth" / "eyes_close.obj");
  std::string message;
  // A placement of another vertex count.
  write_file_atomic(dir / "parts" / "mouth" / "eyes_close.obj", read_file(dir / "meshes" / "neutral.obj"));
  EXPECT_EQ(read_error(dir.path(), &message), ErrorKind::inconsistent);
  EXPECT_NE(message.find("parts/mouth/eyes_close.obj"), std::string::npos) << message;
  // A missing placement.
  fs::remove(dir / "parts" / "mouth" / "eyes_close.obj");
  EXPECT_EQ(read_error(dir.path(), &message), ErrorKind::file_not_found);
  EXPECT_NE(message.find("eyes_close.obj"), std::string::npos) << message;
  write_file_atomic(dir / "parts" / "mouth" / "eyes_close.obj", placement);
  // A bad part name, and a manifest without the parts its basefaces.glb holds.
  auto j = nlohmann::json::parse(manifest);
  j["parts"][0]["name"] = "../eye";
  write_file_atomic(dir / "model.json", j.dump());
  EXPECT_EQ(read_error(dir.path(), &message), ErrorKind::malformed);
  j.erase("parts");
  write_file_atomic(dir / "model.json", j.dump());
  EXPECT_EQ(read_error(dir.path(), &message), ErrorKind::inconsistent);
  EXPECT_NE(message.find("basefaces.glb"), std::string::npos) << message;
  write_file_atomic(dir / "model.json", manifest);
  EXPECT_EQ(read_model_dir(dir.path()).parts.size(), 2u);  // restored: valid again
}

}  // namespace
}  // namespace facecap::blend
