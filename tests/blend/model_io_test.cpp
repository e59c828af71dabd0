// The model directory: what write_model_dir writes, read_model_dir reads back unchanged, and every
// inconsistency the issue names is refused with the right error kind and the culprit named.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "facecap/blend/gltf.h"
#include "facecap/blend/model.h"
#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "facecap/core/image_io.h"
#include "truth_model_cache.h"
#include "blend_checks.h"
#include "test_support.h"

namespace facecap::blend {
namespace {
namespace fs = std::filesystem;

// Every kind of target, for the round trip.
const Model& full_model() { return test::cached_truth_model(test::kSmallTextureSize); }
// The base faces only, for the tests that write a model to damage it or to read one file back:
// 12 faces' files to write instead of 27 (each face's OBJ holds the subject's whole coarse mesh).
const Model& base_face_model() { return test::cached_truth_model(test::kSmallTextureSize, /*with_visemes=*/false); }

ErrorKind read_error(const fs::path& dir, std::string* message) { return test::model_read_error(dir, message); }

TEST(ModelIo, WriteThenReadGivesTheSameModel) {
  test::ScratchDir dir("model-roundtrip");
  const Model& model = full_model();
  write_model_dir(model, dir.path());
  const Model back = read_model_dir(dir.path());
  ASSERT_EQ(back.targets.size(), model.targets.size());
  EXPECT_EQ(back.topology.triangles, model.topology.triangles);
  EXPECT_LT((back.topology.uvs - model.topology.uvs).cwiseAbs().maxCoeff(), 1e-6f);
  EXPECT_EQ((back.neutral.positions - model.neutral.positions).cwiseAbs().maxCoeff(), 0.0f);  // %.9g is exact
  for (std::size_t i = 0; i < model.targets.size(); ++i) {
    EXPECT_EQ(back.targets[i].name, model.targets[i].name);
    EXPECT_EQ(back.targets[i].kind, model.targets[i].kind);
    EXPECT_EQ(back.targets[i].facs, model.targets[i].facs);
    EXPECT_EQ((back.targets[i].positions - model.targets[i].positions).cwiseAbs().maxCoeff(), 0.0f);
    EXPECT_EQ(cv::norm(back.targets[i].texture, model.targets[i].texture, cv::NORM_INF), 0.0);  // PNG is lossless
  }
  ASSERT_EQ(back.wrinkles.regions.size(), model.wrinkles.regions.size());
  ASSERT_FALSE(model.wrinkles.regions.empty());
  EXPECT_EQ(back.wrinkles.regions[0].targets.size(), model.wrinkles.regions[0].targets.size());
  const auto j = nlohmann::json::parse(read_file(dir / "model.json"));
  EXPECT_EQ(j["format"], "facecap-model");
  // The targets in the canonical order (expressions.h): the base faces from nose_wrinkle, then the visemes.
  EXPECT_EQ(j["targets"][0]["facs"], "AU9");
  EXPECT_EQ(j["targets"][12]["kind"], "viseme");
}

// basefaces.glb: the neutral plus one morph target per target, named in mesh.extras.targetNames,
// each morph target exactly the target's displacement.
TEST(ModelIo, BasefacesGlbHoldsOneMorphTargetPerTarget) {
  test::ScratchDir dir("model-glb");
  const Model& model = base_face_model();
  write_model_dir(model, dir.path());
  const GltfMesh g = read_glb_mesh(dir / "basefaces.glb");
  ASSERT_EQ(g.target_names.size(), model.targets.size());
  ASSERT_EQ(g.target_deltas.size(), model.targets.size());
  EXPECT_EQ(g.mesh.vertex_count(), model.topology.vertex_count());
  EXPECT_EQ(g.mesh.triangles, model.topology.triangles);
  for (std::size_t i = 0; i < model.targets.size(); ++i) {
    EXPECT_EQ(g.target_names[i], model.targets[i].name);
    const Eigen::Matrix3Xf delta = model.targets[i].positions - model.neutral.positions;
    EXPECT_LT((g.target_deltas[i] - delta).cwiseAbs().maxCoeff(), 1e-7f) << model.targets[i].name;
  }
  EXPECT_EQ(g.default_weights, std::vector<float>(model.targets.size(), 0.0f));
}

TEST(ModelIo, TexturesOfTwoSizesAreRefusedNamingTheFile) {
  test::ScratchDir dir("model-sizes");
  write_model_dir(base_face_model(), dir.path());
  cv::Mat t = read_image(dir / "textures" / "brow_raise.png");
  cv::resize(t, t, {64, 64});
  write_image(dir / "textures" / "brow_raise.png", t);
  std::string message;
  EXPECT_EQ(read_error(dir.path(), &message), ErrorKind::inconsistent);
  EXPECT_NE(message.find("brow_raise.png"), std::string::npos) << message;
  EXPECT_NE(message.find("64x64"), std::string::npos) << message;
}

TEST(ModelIo, AMeshOfAnotherTopologyIsRefused) {
  test::ScratchDir dir("model-topology");
  write_model_dir(base_face_model(), dir.path());
  // Drop the last triangle of one target's OBJ.
  std::string obj = read_file(dir / "meshes" / "eyes_close.obj");
  obj.erase(obj.rfind("\nf ") + 1);
  write_file_atomic(dir / "meshes" / "eyes_close.obj", obj);
  std::string message;
  EXPECT_EQ(read_error(dir.path(), &message), ErrorKind::inconsistent);
  EXPECT_NE(message.find("eyes_close.obj"), std::string::npos) << message;
}

TEST(ModelIo, ManifestProblemsAreRefused) {
  test::ScratchDir dir("model-manifest");
  write_model_dir(base_face_model(), dir.path());
  const std::string good = read_file(dir / "model.json");
  auto with = [&](const std::function<void(nlohmann::json&)>& edit) {
    auto j = nlohmann::json::parse(good);
    edit(j);
    write_file_atomic(dir / "model.json", j.dump());
    std::string message;
    return std::make_pair(read_error(dir.path(), &message), message);
  };
  EXPECT_EQ(with([](auto& j) { j["version"] = 2; }).first, ErrorKind::unsupported_version);
  EXPECT_EQ(with([](auto& j) { j["format"] = "something-else"; }).first, ErrorKind::unsupported_version);
  EXPECT_EQ(with([](auto& j) { j["targets"][1]["kind"] = "wobble"; }).first, ErrorKind::malformed);
  EXPECT_EQ(with([](auto& j) { j["targets"][1]["name"] = "../../etc"; }).first, ErrorKind::malformed);
  const auto missing = with([](auto& j) { j["targets"].push_back({{"name", "eyes_squint"}, {"kind", "base"}}); });
  EXPECT_EQ(missing.first, ErrorKind::file_not_found);
  EXPECT_NE(missing.second.find("eyes_squint.obj"), std::string::npos) << missing.second;
  write_file_atomic(dir / "model.json", "{ not json");
  std::string message;
  EXPECT_EQ(read_error(dir.path(), &message), ErrorKind::malformed);
  EXPECT_NE(message.find("model.json"), std::string::npos);
}

TEST(ModelIo, WrinklesNamingAnUnknownTargetAreRefused) {
  Model model = base_face_model();
  ASSERT_GE(model.wrinkles.regions.size(), 2u);
  model.wrinkles.regions[0].targets["frown_extreme"] = model.wrinkles.regions[0].neutral;
  EXPECT_NE(model.validate().find("frown_extreme"), std::string::npos);
  Model off = base_face_model();
  off.wrinkles.regions[1].neutral[0].x = 1e30f;  // would make a template of absurd size
  EXPECT_NE(off.validate().find("leaves the texture"), std::string::npos);
  test::ScratchDir dir("model-wrinkles");
  EXPECT_THROW(write_model_dir(model, dir.path()), Error);  // the writer refuses what the reader would
  EXPECT_FALSE(fs::exists(dir / "model.json"));
}

// The landmark vertices and the provenance a builder records come back as written; landmark
// vertices outside the mesh, repeated, or an ibug68 list of another length are refused.
TEST(ModelIo, LandmarkVerticesAndProvenanceRoundTripAndBadOnesAreRefused) {
  Model model = base_face_model();
  ModelLandmarks landmarks{"ibug68", {}};
  for (int i = 0; i < 68; ++i) landmarks.vertices.push_back(3 * i);
  model.landmarks = landmarks;
  model.provenance = {{"session", {{"id", "S001"}}}, {"facecap_version", "0.1.0"}};
  test::ScratchDir dir("model-landmarks");
  write_model_dir(model, dir.path());
  const Model back = read_model_dir(dir.path());
  ASSERT_TRUE(back.landmarks.has_value());
  EXPECT_EQ(back.landmarks->scheme, "ibug68");
  EXPECT_EQ(back.landmarks->vertices, landmarks.vertices);
  EXPECT_EQ(back.provenance, model.provenance);

  Model outside = model;
  outside.landmarks->vertices[5] = static_cast<int>(model.neutral.positions.cols());
  EXPECT_NE(outside.validate().find("outside the mesh"), std::string::npos) << outside.validate();
  Model twice = model;
  twice.landmarks->vertices[5] = twice.landmarks->vertices[4];
  EXPECT_NE(twice.validate().find("twice"), std::string::npos) << twice.validate();
  Model short_list = model;
  short_list.landmarks->vertices.pop_back();
  EXPECT_NE(short_list.validate().find("not 68"), std::string::npos) << short_list.validate();

  auto manifest = nlohmann::json::parse(read_file(dir / "model.json"));
  manifest["landmarks"]["vertices"][0] = "nose";
  write_file_atomic(dir / "model.json", manifest.dump());
  std::string message;
  EXPECT_EQ(read_error(dir.path(), &message), ErrorKind::malformed);
  EXPECT_NE(message.find("landmarks"), std::string::npos) << message;
}

TEST(ModelIo, ObjParserRefusesBrokenFilesWithTheLine) {
  const std::string good = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n";
  EXPECT_EQ(parse_obj(good, "ok.obj").vertex_count(), 3);
  for (const std::string& bad : {std::string("v 0 0\n"), std::string("v 0 0 nan\n"), good + "f 1/1 2/2 4/4\n", good + "f 1/2 2/2 3/3\n",
                                 good + "f 1/1 2/2 3/3 1/1\n", good + "bogus 1\n", std::string("v 0 0 0\nf 1 1 1\n")}) {
    try {
      parse_obj(bad, "bad.obj");
      ADD_FAILURE() << "accepted: " << bad;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::malformed);
      EXPECT_NE(std::string(e.what()).find("bad.obj"), std::string::npos);
    }
  }
}

}  // namespace
}  // namespace facecap::blend
