// The speech animation glb (animated_gltf.h): read back with tinygltf, it holds the model's
// meshes and one animation whose channels drive every mesh's morph weights with the track's
// frames; the Khronos validator accepts it when the tree has the validator's install script.
#include <gtest/gtest.h>

#include <cstring>
#include <set>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include "facecap/blend/model.h"
#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "facecap/lipsync/animated_gltf.h"
#include "hand_made_tracks.h"
#include "test_support.h"
#include "truth_model_cache.h"

namespace facecap::lipsync {
namespace {
namespace fs = std::filesystem;

// The ground-truth model with a part beside the face (one triangle behind the lips, still in
// every target), so that the animation must drive a second mesh.
blend::Model model_with_a_part() {
  blend::Model m = test::cached_truth_model(test::kSmallTextureSize);
  blend::Part mouth;
  mouth.name = "mouth";
  mouth.mesh.positions.resize(3, 3);
  mouth.mesh.positions << -0.01f, 0.01f, 0.0f, 0.05f, 0.05f, 0.06f, 0.62f, 0.62f, 0.62f;
  mouth.mesh.uvs.resize(2, 3);
  mouth.mesh.uvs << 0.1f, 0.9f, 0.5f, 0.1f, 0.1f, 0.9f;
  mouth.mesh.triangles.resize(3, 1);
  mouth.mesh.triangles << 0, 1, 2;
  mouth.texture = cv::Mat(8, 8, CV_8UC3, cv::Scalar(40, 40, 120));
  mouth.target_positions.assign(m.targets.size(), mouth.mesh.positions);
  m.parts.push_back(mouth);
  return m;
}

tinygltf::Model parse_glb(const std::string& bytes) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model m;
  std::string err, warn;
  EXPECT_TRUE(loader.LoadBinaryFromMemory(&m, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                          static_cast<unsigned int>(bytes.size())))
      << err;
  return m;
}

std::vector<float> floats_of(const tinygltf::Model& m, int accessor) {
  const tinygltf::Accessor& a = m.accessors.at(static_cast<std::size_t>(accessor));
  EXPECT_EQ(a.componentType, TINYGLTF_COMPONENT_TYPE_FLOAT);
  EXPECT_EQ(a.type, TINYGLTF_TYPE_SCALAR);
  const tinygltf::BufferView& v = m.bufferViews.at(static_cast<std::size_t>(a.bufferView));
  std::vector<float> out(a.count);
  std::memcpy(out.data(), m.buffers.at(static_cast<std::size_t>(v.buffer)).data.data() + v.byteOffset + a.byteOffset, 4 * a.count);
  return out;
}

TEST(AnimatedGltf, OneAnimationDrivesEveryMeshsWeightsWithTheTracksFrames) {
  const blend::Model model = model_with_a_part();
  const WeightTrack track = test::speech_like_track(30, 1.0);
  const tinygltf::Model glb = parse_glb(format_animated_glb(model, track));
  ASSERT_EQ(glb.meshes.size(), 2u);
  ASSERT_EQ(glb.animations.size(), 1u);
  const tinygltf::Animation& animation = glb.animations[0];
  ASSERT_EQ(animation.channels.size(), 2u) << "one channel per mesh: the face and its part";
  const auto frames = static_cast<std::size_t>(track.frame_count());
  const std::size_t targets = model.targets.size();
  const int aa = model.find("viseme_aa"), pp = model.find("viseme_PP");
  std::set<int> meshes_driven;
  for (const tinygltf::AnimationChannel& channel : animation.channels) {
    EXPECT_EQ(channel.target_path, "weights");
    const tinygltf::Node& node = glb.nodes.at(static_cast<std::size_t>(channel.target_node));
    ASSERT_GE(node.mesh, 0);
    meshes_driven.insert(node.mesh);
    EXPECT_EQ(glb.meshes[static_cast<std::size_t>(node.mesh)].primitives[0].targets.size(), targets);
    const tinygltf::AnimationSampler& sampler = animation.samplers.at(static_cast<std::size_t>(channel.sampler));
    EXPECT_EQ(sampler.interpolation, "LINEAR");
    const std::vector<float> times = floats_of(glb, sampler.input);
    const std::vector<float> weights = floats_of(glb, sampler.output);
    ASSERT_EQ(times.size(), frames);
    ASSERT_EQ(weights.size(), frames * targets);
    EXPECT_FLOAT_EQ(times.back(), 1.0f);
    EXPECT_FLOAT_EQ(static_cast<float>(glb.accessors[static_cast<std::size_t>(sampler.input)].maxValues.at(0)), 1.0f);
    double others = 0;
    for (std::size_t f = 0; f < frames; ++f) {
      EXPECT_FLOAT_EQ(times[f], static_cast<float>(f / 30.0));
      EXPECT_FLOAT_EQ(weights[f * targets + static_cast<std::size_t>(aa)], track.frames[f][1]) << "frame " << f;
      EXPECT_FLOAT_EQ(weights[f * targets + static_cast<std::size_t>(pp)], track.frames[f][0]) << "frame " << f;
      for (std::size_t k = 0; k < targets; ++k)
        if (static_cast<int>(k) != aa && static_cast<int>(k) != pp) others += weights[f * targets + k];
    }
    EXPECT_EQ(others, 0.0) << "targets the track does not name must stay at 0";
  }
  EXPECT_EQ(meshes_driven, (std::set<int>{0, 1}));
}

TEST(AnimatedGltf, ATrackTargetTheModelLacksIsInconsistent) {
  WeightTrack track = test::speech_like_track(30, 0.2);
  track.targets[1] = "smile_wide";
  EXPECT_EQ(test::thrown_kind([&] { format_animated_glb(test::cached_truth_model(test::kSmallTextureSize), track); }),
            ErrorKind::inconsistent);
}

// The Khronos glTF validator as the build's tests run it (scripts/fetch-gltf-validator.sh installs
// the pinned npm package and prints its folder; tests/tools/validate-gltf.js CACHE FILE prints the
// report): no errors, no warnings, and one animation in the report.
TEST(AnimatedGltf, TheGltfValidatorAcceptsIt) {
  const fs::path root = test::fixtures().parent_path();
  const fs::path install = root / "scripts" / "fetch-gltf-validator.sh", run = root / "tests" / "tools" / "validate-gltf.js";
  if (!fs::exists(install) || !fs::exists(run)) GTEST_SKIP() << "this tree has no glTF validator to run (" << install << ")";
  const auto cache = test::run_process("/bin/bash", {install.string()}, 300);
  if (cache.exit_code == 77) GTEST_SKIP() << cache.err;
  ASSERT_EQ(cache.exit_code, 0) << cache.err;

  test::ScratchDir dir("animated-gltf");
  write_file_atomic(dir / "speech.glb", format_animated_glb(model_with_a_part(), test::speech_like_track(30, 1.0)));
  const auto r = test::run_process("/usr/bin/env", {"node", run.string(), cache.out.substr(0, cache.out.find('\n')), (dir / "speech.glb").string()});
  const nlohmann::json report = nlohmann::json::parse(r.out, nullptr, false);
  ASSERT_TRUE(report.is_object()) << r.out << r.err;
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(report["issues"].value("numErrors", -1), 0) << report["issues"].dump(1);
  EXPECT_EQ(report["issues"].value("numWarnings", -1), 0) << report["issues"].dump(1);
  EXPECT_EQ(report["info"].value("animationCount", -1), 1);
}

}  // namespace
}  // namespace facecap::lipsync
