// The standard wireframe asset (assets/wireframe/, docs/formats.md "Standard wireframe"): it loads,
// keeps MediaPipe's 468 vertices with their meaning, has its mouth and eyes open, names a region
// for every vertex, is re-derived byte for byte from its source, and a damaged copy is refused.
#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "facecap/core/file_io.h"
#include "facecap/fusion/mesh_boundary.h"
#include "facecap/fusion/wireframe.h"
#include "test_support.h"

namespace facecap::fusion {
namespace {

namespace fs = std::filesystem;

const StandardWireframe& wireframe() {
  static const StandardWireframe w = load_standard_wireframe();
  return w;
}

const char* const kCanonical = "face/mediapipe-canonical";

// The canonical OBJ read independently of the code under test: positions (cm, y up, z to the
// viewer) and each vertex's texture coordinate (through the corners' separate vt numbers).
struct CanonicalMesh {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector2f> uvs;  // OBJ's v upwards
  int triangles = 0;
};

CanonicalMesh read_canonical() {
  CanonicalMesh m;
  std::vector<Eigen::Vector2f> vt;
  std::map<int, int> vt_of_v;
  std::istringstream in(read_file(test::shared_data() / kCanonical / "canonical_face_model.obj"));
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "v") {
      Eigen::Vector3f p;
      words >> p.x() >> p.y() >> p.z();
      m.positions.push_back(p);
    } else if (key == "vt") {
      Eigen::Vector2f t;
      words >> t.x() >> t.y();
      vt.push_back(t);
    } else if (key == "f") {
      ++m.triangles;
      std::string corner;
      while (words >> corner) vt_of_v[std::stoi(corner) - 1] = std::stoi(corner.substr(corner.find('/') + 1)) - 1;
    }
  }
  for (std::size_t v = 0; v < m.positions.size(); ++v) m.uvs.push_back(vt[static_cast<std::size_t>(vt_of_v.at(static_cast<int>(v)))]);
  return m;
}

TEST(FusionWireframe, LoadsWithTheDocumentedCounts) {
  const StandardWireframe& w = wireframe();
  EXPECT_EQ(w.vertex_count(), 6990);
  EXPECT_EQ(w.mesh.triangle_count(), 13632);
  EXPECT_EQ(w.validate(), "");
  // Metres: the canonical face is about 15.5 cm wide.
  const float width = w.mesh.positions.row(0).maxCoeff() - w.mesh.positions.row(0).minCoeff();
  EXPECT_NEAR(width, 0.155, 0.005);
}

TEST(FusionWireframe, OriginalVerticesKeepTheirPositionsInMetresAndTheirUvs) {
  FACECAP_SKIP_WITHOUT_SHARED_DATA(kCanonical);
  const CanonicalMesh c = read_canonical();
  ASSERT_EQ(c.positions.size(), 468u);
  const StandardWireframe& w = wireframe();
  for (int v = 0; v < 468; ++v) {
    // cm to m, y and z turned (the wireframe's frame); %.9g in the OBJ keeps the float exactly.
    const Eigen::Vector3f expected(0.01f * c.positions[v].x(), -0.01f * c.positions[v].y(), -0.01f * c.positions[v].z());
    EXPECT_LT((w.mesh.positions.col(v) - expected).norm(), 1e-7f) << "vertex " << v;
    // OBJ's v is upwards, the mesh's downwards (blend/mesh.h); 1 - (1 - v) in float rounds by 1e-7.
    EXPECT_NEAR(w.mesh.uvs(0, v), c.uvs[v].x(), 1e-6f) << "vertex " << v;
    EXPECT_NEAR(w.mesh.uvs(1, v), 1.0f - c.uvs[v].y(), 1e-6f) << "vertex " << v;
  }
  // Nothing was removed beyond the 46 fill triangles, and each remaining one became 16.
  EXPECT_EQ(w.mesh.triangle_count(), 16 * (c.triangles - 46));
}

TEST(FusionWireframe, Ibug68IndicesAreTheTablesAndMirrorLeftAndRight) {
  const StandardWireframe& w = wireframe();
  // iBUG's mirror pairs: jaw 0..16, brows 17..26, nose wings 31..35, eyes, mouth.
  auto mirror = [](int i) {
    static const std::map<int, int> pairs = [] {
      std::map<int, int> p;
      auto add_range = [&p](int a0, int b0, int n) {
        for (int k = 0; k < n; ++k) p[a0 + k] = b0 - k, p[b0 - k] = a0 + k;
      };
      add_range(0, 16, 8);
      add_range(17, 26, 5);
      add_range(31, 35, 2);
      add_range(36, 45, 4);   // 36..39 <-> 45..42
      add_range(40, 47, 2);   // 40, 41 <-> 47, 46
      add_range(48, 54, 3);
      add_range(55, 59, 2);
      add_range(60, 64, 2);
      add_range(65, 67, 1);
      return p;
    }();
    const auto it = pairs.find(i);
    return it == pairs.end() ? i : it->second;
  };
  for (int i = 0; i < 68; ++i) {
    const Eigen::Vector3f p = w.mesh.positions.col(w.ibug68[i]);
    const Eigen::Vector3f q = w.mesh.positions.col(w.ibug68[mirror(i)]);
    EXPECT_LT((p - Eigen::Vector3f(-q.x(), q.y(), q.z())).norm(), 1e-6f) << "iBUG point " << i;
  }
  // The nose tip (30) is the most forward vertex (least z), the chin (8) the lowest (largest y).
  Eigen::Index forward = 0, lowest = 0;
  w.mesh.positions.leftCols(468).row(2).minCoeff(&forward);
  w.mesh.positions.leftCols(468).row(1).maxCoeff(&lowest);
  EXPECT_EQ(w.ibug68[30], forward);
  EXPECT_EQ(w.ibug68[8], lowest);
  if (!test::missing_shared_data(kCanonical).empty()) return;
  const auto table = nlohmann::json::parse(read_file(test::shared_data() / kCanonical / "ibug68_to_mediapipe468.json"))["indices"];
  for (int i = 0; i < 68; ++i) EXPECT_EQ(w.ibug68[i], table[i].get<int>()) << "iBUG point " << i;
}

TEST(FusionWireframe, MouthAndEyesAreOpenBoundaryLoops) {
  const StandardWireframe& w = wireframe();
  const auto loops = boundary_loops(w.mesh.triangles);
  EXPECT_EQ(loops.size(), 4u);  // the outline, the mouth, two eyes: nothing else was opened
  for (const char* name : {"mouth", "eye_left", "eye_right", "outline"}) {
    ASSERT_TRUE(w.boundary_loops.count(name)) << name;
    EXPECT_TRUE(is_boundary_loop(w.mesh.triangles, w.boundary_loops.at(name))) << name;
  }
  auto holds = [&](const char* loop, int first, int last) {
    const std::set<int> on(w.boundary_loops.at(loop).begin(), w.boundary_loops.at(loop).end());
    for (int i = first; i <= last; ++i) EXPECT_TRUE(on.count(w.ibug68[i])) << loop << " lacks iBUG point " << i;
  };
  holds("mouth", 60, 67);      // the inner lip points
  holds("eye_right", 36, 41);  // the subject's right eye, iBUG's first
  holds("eye_left", 42, 47);
  holds("outline", 0, 16);     // the jaw line
  // Each margin: the canonical ring (20, 16, 16 vertices) with a midpoint per edge, twice over.
  EXPECT_EQ(w.boundary_loops.at("mouth").size(), 80u);
  EXPECT_EQ(w.boundary_loops.at("eye_left").size(), 64u);
  EXPECT_EQ(w.boundary_loops.at("eye_right").size(), 64u);
}

TEST(FusionWireframe, RegionsCoverEveryVertexAndHoldTheirLandmarks) {
  const StandardWireframe& w = wireframe();
  ASSERT_EQ(static_cast<int>(w.vertex_regions.size()), w.vertex_count());
  for (int r = 0; r < kFaceRegionCount; ++r)
    EXPECT_GT(w.vertices_in(static_cast<FaceRegion>(r)).size(), 50u) << to_string(static_cast<FaceRegion>(r));
  const std::map<int, FaceRegion> expected = {
      {30, FaceRegion::nose},       {28, FaceRegion::nose},       {8, FaceRegion::chin},
      {19, FaceRegion::brow_right}, {24, FaceRegion::brow_left},  {37, FaceRegion::eye_right},
      {44, FaceRegion::eye_left},   {51, FaceRegion::mouth},      {57, FaceRegion::mouth},
      {62, FaceRegion::mouth},      {1, FaceRegion::cheek_right}, {15, FaceRegion::cheek_left},
      {4, FaceRegion::jaw},         {12, FaceRegion::jaw}};
  for (const auto& [point, region] : expected)
    EXPECT_EQ(to_string(w.vertex_regions[w.ibug68[point]]), to_string(region)) << "iBUG point " << point;
  // The top of the face (least y) is forehead.
  Eigen::Index top = 0;
  w.mesh.positions.row(1).minCoeff(&top);
  EXPECT_EQ(w.vertex_regions[top], FaceRegion::forehead);
  // The rigid regions lie inside the regions they are named after.
  ASSERT_EQ(w.rigid_regions.size(), 2u);
  for (int v : w.rigid_regions.at("forehead")) EXPECT_EQ(w.vertex_regions[v], FaceRegion::forehead);
  for (int v : w.rigid_regions.at("nose_bridge")) EXPECT_EQ(w.vertex_regions[v], FaceRegion::nose);
  EXPECT_GT(w.rigid_regions.at("forehead").size(), 100u);
  EXPECT_GT(w.rigid_regions.at("nose_bridge").size(), 100u);
}

TEST(FusionWireframe, RederivingFromTheSourceGivesTheCommittedBytes) {
  FACECAP_SKIP_WITHOUT_SHARED_DATA(kCanonical);
  test::ScratchDir out("fusion_wireframe_derive");
  const test::ProcessResult r = test::run_process(
      FACECAP_DERIVE_WIREFRAME, {"--source", (test::shared_data() / kCanonical).string(), "--out", out.path().string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* file : {"standard_wireframe.obj", "standard_wireframe.json"}) {
    EXPECT_TRUE(read_file(out / file) == read_file(fs::path(FACECAP_SOURCE_ASSETS_DIR) / "wireframe" / file))
        << file << " differs from the committed asset: run scripts/derive-wireframe.sh";
  }
}

// A copy of the asset in a scratch folder with its JSON changed by `edit`.
fs::path damaged_copy(const test::ScratchDir& dir, const std::function<void(nlohmann::json&)>& edit) {
  const fs::path source = fs::path(FACECAP_SOURCE_ASSETS_DIR) / "wireframe";
  fs::copy_file(source / "standard_wireframe.obj", dir / "standard_wireframe.obj", fs::copy_options::overwrite_existing);
  nlohmann::json j = nlohmann::json::parse(read_file(source / "standard_wireframe.json"));
  edit(j);
  write_file_atomic(dir / "standard_wireframe.json", j.dump());
  return dir / "standard_wireframe.json";
}

TEST(FusionWireframe, DamagedAssetIsRefusedWithItsKind) {
  test::ScratchDir dir("fusion_wireframe_damaged");
  auto kind_of = [&](const std::function<void(nlohmann::json&)>& edit) {
    const fs::path path = damaged_copy(dir, edit);
    return test::thrown_kind([&] { read_standard_wireframe(path); });
  };
  EXPECT_EQ(kind_of([](nlohmann::json&) {}), std::nullopt);
  EXPECT_EQ(kind_of([](nlohmann::json& j) { j["version"] = 2; }), ErrorKind::unsupported_version);
  EXPECT_EQ(kind_of([](nlohmann::json& j) { j["vertex_regions"].erase(0); }), ErrorKind::malformed);
  EXPECT_EQ(kind_of([](nlohmann::json& j) { j["vertex_regions"][5] = 99; }), ErrorKind::malformed);
  EXPECT_EQ(kind_of([](nlohmann::json& j) { j["ibug68"][3] = 7000; }), ErrorKind::malformed);
  EXPECT_EQ(kind_of([](nlohmann::json& j) { j["regions"][0] = "scalp"; }), ErrorKind::malformed);
  EXPECT_EQ(kind_of([](nlohmann::json& j) { j["rigid_regions"].erase("forehead"); }), ErrorKind::malformed);
  // A loop through the middle of the face is no boundary.
  EXPECT_EQ(kind_of([](nlohmann::json& j) { j["boundary_loops"]["mouth"] = {1, 4, 5}; }), ErrorKind::malformed);
  EXPECT_EQ(kind_of([](nlohmann::json& j) { j["mesh"] = "../elsewhere.obj"; }), ErrorKind::malformed);
  EXPECT_EQ(kind_of([](nlohmann::json& j) { j["mesh"] = "missing.obj"; }), ErrorKind::file_not_found);
  test::write_text(dir / "standard_wireframe.json", "{\"format\": \"facecap-wireframe\", \"version\": 1, ");
  EXPECT_EQ(test::thrown_kind([&] { read_standard_wireframe(dir / "standard_wireframe.json"); }), ErrorKind::malformed);
}

}  // namespace
}  // namespace facecap::fusion
