#include "facecap/sim/truth_model.h"

#include <algorithm>
#include <map>
#include <opencv2/imgproc.hpp>

#include "facecap/blend/expressions.h"
#include "facecap/core/error.h"

namespace facecap::sim {
namespace {

// A closed loop (the chin's dimple pits are small rings) has no axis to lay a strip along: the
// wrinkle rule is for line wrinkles, so such lines stay out of wrinkles.json (they are still in the
// textures, where rgb, diff and emphasis blend them).
bool is_line(const blend::Polyline& line) {
  return line.size() >= 2 && cv::norm(line.front() - line.back()) >= 1.0 && blend::polyline_length(line) >= 2.0;
}

}  // namespace

bool TruthModelOptions::IsValid(std::string* error) const {
  std::string why;
  if (texture_size < 64 || texture_size > 4096) why = "texture size must be 64..4096 pixels";
  else if (skin < 0 || skin > 6) why = "skin type must be 0 (the scan's) or 1..6 (Fitzpatrick I..VI)";
  else if (!(subject_distance_m > 0.1 && subject_distance_m < 5)) why = "subject distance must be 0.1..5 m";
  else if (identity < 0) why = "identity must be 0 or more";
  if (error) *error = why;
  return why.empty();
}

cv::Mat encode_albedo(const cv::Mat& linear_albedo) {
  // The subject decodes its photograph with a 2.2 power (subject.cpp); encoding with its inverse
  // gives back the photograph's levels wherever the expression left the albedo alone.
  cv::Mat clipped = cv::max(linear_albedo, 0.0);
  clipped = cv::min(clipped, 1.0);
  cv::pow(clipped, 1.0 / 2.2, clipped);
  cv::Mat out;
  clipped.convertTo(out, CV_8UC3, 255.0);  // rounds to the nearest level
  return out;
}

blend::Model make_truth_model(const Subject& subject, const TruthModelOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(ErrorKind::usage, "truth model", why);
  const blend::Mesh& rest = subject.rest_mesh();
  const Eigen::Matrix3Xi& coarse = subject.coarse_triangles();
  const int vertex_count = coarse.maxCoeff() + 1;
  const Rigid3d rig_from_head = default_head_pose(options.subject_distance_m);
  const Eigen::Matrix3f rotation = rig_from_head.rotation.toRotationMatrix().cast<float>();
  const Eigen::Vector3f translation = rig_from_head.translation.cast<float>();

  blend::Model model;
  // Identity 0 keeps the text it always had, so that its model.json is unchanged.
  model.subject = "virtual subject, ground truth (seed " + std::to_string(options.seed) +
                  (subject.identity() == 0 ? "" : ", identity " + std::to_string(subject.identity())) + ")";
  model.topology.positions.resize(3, vertex_count);
  model.topology.uvs = rest.uvs.leftCols(vertex_count);
  model.topology.triangles = coarse;

  auto rig_positions = [&](const FaceState& face) {
    Eigen::Matrix3Xf p(3, vertex_count);
    for (int v = 0; v < vertex_count; ++v) p.col(v) = rotation * face.positions.col(v) + translation;
    return p;
  };

  const FaceState neutral = subject.face(std::string(blend::kNeutral));
  if (neutral.albedo.cols != options.texture_size || neutral.albedo.rows != options.texture_size)
    throw Error(ErrorKind::usage, "truth model",
                "the subject's textures are " + std::to_string(neutral.albedo.cols) + " pixels, not " + std::to_string(options.texture_size));
  model.topology.positions = rig_positions(neutral);
  blend::compute_normals(model.topology.positions, model.topology.triangles, &model.topology.normals);
  model.neutral = blend::make_face(std::string(blend::kNeutral), model.topology.positions, encode_albedo(neutral.albedo));

  const int size = options.texture_size;
  auto to_pixel = [&](const SurfacePoint& s) {
    const Eigen::Vector2f t = subject.uv(s);
    return cv::Point2f(t.x() * static_cast<float>(size) - 0.5f, t.y() * static_cast<float>(size) - 0.5f);
  };

  // Regions by name, in the order they first appear. The subject names a wrinkle by where it lies
  // ("forehead", "crows_feet_left") and draws several lines under one name; each line is a region
  // of its own here ("forehead_1".."forehead_4", counted in the subject's drawing order, which is
  // the same for every expression), because a region holds one polyline per target.
  std::vector<blend::WrinkleRegion> regions;
  std::map<std::string, std::size_t> region_index;
  for (const std::string& name : Subject::expressions()) {
    const auto e = blend::find_expression(name);
    // Subject::expressions() starts with the neutral, which is the model's neutral, not a target.
    if (e && e->kind == blend::TargetKind::neutral) continue;
    if (!options.with_visemes && (!e || e->kind != blend::TargetKind::base)) continue;
    const FaceState face = subject.face(name);
    model.targets.push_back(blend::make_face(name, rig_positions(face), encode_albedo(face.albedo)));

    std::map<std::string, int> lines_named;
    for (const WrinklePolyline& w : face.wrinkles) ++lines_named[w.region];
    std::map<std::string, int> seen;
    for (const WrinklePolyline& w : face.wrinkles) {
      const int k = ++seen[w.region];
      blend::Polyline line;
      for (const SurfacePoint& s : w.points) line.push_back(to_pixel(s));
      if (!is_line(line)) continue;
      const std::string id = lines_named[w.region] == 1 ? w.region : w.region + "_" + std::to_string(k);
      auto [it, added] = region_index.try_emplace(id, regions.size());
      if (added) {
        blend::WrinkleRegion r;
        r.name = id;
        // The subject draws a wrinkle at fixed points of the skin, so in the neutral's layout its
        // axis at rest is where the expressions draw it; the neutral itself shows no wrinkle.
        r.neutral = line;
        regions.push_back(std::move(r));
      }
      regions[it->second].targets[name] = std::move(line);
    }
  }
  model.wrinkles.texture_width = model.wrinkles.texture_height = size;
  model.wrinkles.regions = std::move(regions);
  return model;
}

blend::Model make_truth_model(const TruthModelOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(ErrorKind::usage, "truth model", why);
  SubjectOptions so = subject_files(options.asset_dir);
  so.texture_size = options.texture_size;
  so.identity = options.identity;
  so.skin = options.skin;
  const Subject subject(so);
  return make_truth_model(subject, options);
}

}  // namespace facecap::sim
