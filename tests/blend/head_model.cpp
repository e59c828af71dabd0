#include "head_model.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "facecap/blend/gltf.h"
#include "facecap/core/assets.h"
#include "facecap/core/image_io.h"
#include "test_support.h"

namespace facecap::test {
namespace {

using blend::Polyline;

// A polyline moved and scaled about its own centre: similar shapes keep their arc-length
// parametrisation, so the weight-interpolated axis is the vertex-wise interpolation.
Polyline moved(const Polyline& line, cv::Point2f shift, float scale = 1.0f) {
  cv::Point2f c(0, 0);
  for (const auto& p : line) c += p;
  c *= 1.0f / static_cast<float>(line.size());
  Polyline out;
  for (const auto& p : line) out.push_back(c + scale * (p - c) + shift);
  return out;
}

struct TargetPlan {
  std::string name;
  cv::Point2f anchor;       // texture pixel (1024 scale) the deformation centres on
  Eigen::Vector3f motion;   // metres, rig frame, at the anchor
  cv::Scalar tint;          // BGR colour change at the anchor (levels)
};

}  // namespace

double distance_to_polyline(const cv::Point2f& p, const Polyline& line) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j + 1 < line.size(); ++j) {
    const cv::Point2f a = line[j], ab = line[j + 1] - line[j];
    const float len2 = ab.dot(ab);
    const float u = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0f, 1.0f) : 0.0f;
    best = std::min(best, cv::norm(p - (a + u * ab)));
  }
  return best;
}

void paint_wrinkle(cv::Mat& texture, const Polyline& line, float depth, float sigma) {
  const cv::Rect box = cv::boundingRect(line);
  const int pad = static_cast<int>(std::ceil(4 * sigma)) + 1;
  const cv::Rect area = cv::Rect(box.x - pad, box.y - pad, box.width + 2 * pad, box.height + 2 * pad) & cv::Rect(0, 0, texture.cols, texture.rows);
  for (int y = area.y; y < area.y + area.height; ++y) {
    for (int x = area.x; x < area.x + area.width; ++x) {
      const double d = distance_to_polyline(cv::Point2f(static_cast<float>(x), static_cast<float>(y)), line);
      if (d > 4 * sigma) continue;
      const double k = depth * std::exp(-d * d / (2.0 * sigma * sigma));
      auto& px = texture.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c) px[c] = cv::saturate_cast<uchar>(px[c] - k);
    }
  }
}

blend::Mesh load_head_mesh() {
  blend::GltfMesh g = blend::read_glb_mesh(asset_path("face/leeperrysmith-head/LeePerrySmith.glb"));
  blend::Mesh mesh = g.mesh;
  // Scan units are about 2 cm; the scan is y-up facing +z. The rig frame is y-down with the
  // camera looking along +z, so turn half a turn about x (facing the camera) and move it out.
  Eigen::Matrix3f flip = Eigen::Vector3f(1, -1, -1).asDiagonal();
  mesh.positions = (0.02f * flip * mesh.positions).colwise() + Eigen::Vector3f(0, 0, 0.6f);
  // This scan's texture coordinates run v upwards (three.js loads its albedo with flipY), unlike
  // glTF's v downwards: the nose tip has v = 0.61 and sits at row 0.39 of Map-COL.jpg.
  mesh.uvs.row(1) = (1.0f - mesh.uvs.row(1).array()).matrix();
  blend::compute_normals(mesh.positions, mesh.triangles, &mesh.normals);
  return mesh;
}

cv::Mat load_head_albedo(int size) {
  cv::Mat albedo = read_image(asset_path("face/leeperrysmith-head/Map-COL.jpg"));
  if (albedo.channels() == 4) cv::cvtColor(albedo, albedo, cv::COLOR_BGRA2BGR);
  if (albedo.cols != size) cv::resize(albedo, albedo, cv::Size(size, size), 0, 0, cv::INTER_AREA);
  return albedo;
}

blend::Model make_head_model(const HeadModelOptions& options) {
  const blend::Mesh mesh = load_head_mesh();
  const cv::Mat albedo = load_head_albedo(options.texture_size);
  const float s = static_cast<float>(options.texture_size) / 1024.0f;
  blend::Model model;
  model.subject = "leeperrysmith-test";
  model.topology = mesh;
  model.neutral = blend::make_face("neutral", mesh.positions, albedo);

  // Where each base face acts (texture pixels at 1024) and how it moves the skin.
  const std::vector<TargetPlan> plans = {
      {"nose_wrinkle", {512, 330}, {0, -0.003f, -0.002f}, {0, 0, 12}},
      {"brow_knit", {512, 250}, {0, 0.003f, -0.001f}, {0, 0, 8}},
      {"eyes_wide", {512, 295}, {0, -0.002f, 0}, {6, 6, 6}},
      {"brow_raise", {512, 225}, {0, -0.006f, 0}, {0, 6, 10}},
      {"mouth_open_wide", {512, 520}, {0, 0.012f, 0.002f}, {0, 0, 10}},
      {"eyes_close", {512, 300}, {0, 0.002f, 0}, {0, 0, 6}},
      {"cheek_raise", {512, 410}, {0, -0.004f, -0.003f}, {0, 0, 18}},
      {"upper_lip_raise", {512, 455}, {0, -0.003f, -0.001f}, {0, 0, 10}},
      {"lower_lip_depress", {512, 500}, {0, 0.004f, 0}, {0, 0, 8}},
      {"mouth_corner_depress", {512, 530}, {0, 0.003f, 0}, {10, 0, 0}},
      {"mouth_stretch", {512, 480}, {0.0f, 0.0f, 0.002f}, {0, 0, 8}},
  };
  // Pixel position of every vertex in the texture, for placing deformations.
  Eigen::Matrix2Xf pix(2, mesh.vertex_count());
  for (int v = 0; v < mesh.vertex_count(); ++v) pix.col(v) = mesh.uvs.col(v) * 1024.0f - Eigen::Vector2f(0.5f, 0.5f);
  const float sigma_geo = 70.0f;  // texture pixels: a region the size of a forehead or a cheek
  for (const TargetPlan& p : plans) {
    Eigen::Matrix3Xf positions = mesh.positions;
    for (int v = 0; v < mesh.vertex_count(); ++v) {
      const float d2 = (pix.col(v) - Eigen::Vector2f(p.anchor.x, p.anchor.y)).squaredNorm();
      positions.col(v) += std::exp(-d2 / (2 * sigma_geo * sigma_geo)) * p.motion;
    }
    cv::Mat texture = albedo.clone();
    // A faint smooth colour change (flushing, stretched skin) around the anchor.
    for (int y = 0; y < texture.rows; ++y) {
      for (int x = 0; x < texture.cols; ++x) {
        const float dx = x / s - p.anchor.x, dy = y / s - p.anchor.y;
        const float g = std::exp(-(dx * dx + dy * dy) / (2 * 90.0f * 90.0f));
        if (g < 0.02f) continue;
        auto& px = texture.at<cv::Vec3b>(y, x);
        for (int c = 0; c < 3; ++c) px[c] = cv::saturate_cast<uchar>(px[c] + g * p.tint[c]);
      }
    }
    model.targets.push_back(blend::make_face(p.name, std::move(positions), std::move(texture)));
  }

  // Wrinkle regions: the neutral's rest axis and, per target, where its wrinkle lies.
  auto scaled = [&](Polyline line) {
    for (auto& q : line) q = cv::Point2f((q.x + 0.5f) * s - 0.5f, (q.y + 0.5f) * s - 0.5f);
    return line;
  };
  struct RegionPlan {
    std::string name;
    Polyline neutral;
    std::vector<std::pair<std::string, Polyline>> targets;
  };
  const Polyline forehead = {{440, 212}, {480, 205}, {520, 203}, {560, 205}, {600, 212}};
  const Polyline glabella = {{500, 248}, {502, 262}, {505, 278}};
  const Polyline crow_left = {{392, 288}, {384, 300}, {380, 314}};
  const Polyline crow_right = {{632, 288}, {640, 300}, {644, 314}};
  const Polyline nasolabial_left = {{468, 398}, {458, 420}, {452, 446}, {454, 470}};
  const Polyline nasolabial_right = {{556, 398}, {566, 420}, {572, 446}, {570, 470}};
  const Polyline nose_bridge = {{494, 322}, {512, 318}, {530, 322}};
  const Polyline chin = {{488, 588}, {512, 596}, {536, 588}};
  const std::vector<RegionPlan> regions = {
      {"forehead_lines", forehead, {{"brow_raise", moved(forehead, {0, -12})}, {"eyes_wide", moved(forehead, {0, -6}, 0.9f)}}},
      {"glabellar_lines", glabella, {{"brow_knit", moved(glabella, {-7, 2})}, {"nose_wrinkle", moved(glabella, {4, 6}, 0.8f)}}},
      {"crows_feet_left", crow_left, {{"eyes_close", moved(crow_left, {-6, 2})}, {"cheek_raise", moved(crow_left, {-3, -6})}}},
      {"crows_feet_right", crow_right, {{"eyes_close", moved(crow_right, {6, 2})}, {"cheek_raise", moved(crow_right, {3, -6})}}},
      {"nasolabial_left", nasolabial_left,
       {{"cheek_raise", moved(nasolabial_left, {-8, -6})}, {"mouth_stretch", moved(nasolabial_left, {-10, 4})}, {"upper_lip_raise", moved(nasolabial_left, {-4, -8}, 0.9f)}}},
      {"nasolabial_right", nasolabial_right,
       {{"cheek_raise", moved(nasolabial_right, {8, -6})}, {"mouth_stretch", moved(nasolabial_right, {10, 4})}, {"upper_lip_raise", moved(nasolabial_right, {4, -8}, 0.9f)}}},
      {"nose_bridge_lines", nose_bridge, {{"nose_wrinkle", moved(nose_bridge, {0, -8})}}},
      {"chin_dimpling", chin, {{"mouth_corner_depress", moved(chin, {0, 6}, 1.1f)}, {"lower_lip_depress", moved(chin, {0, 10})}}},
  };
  model.wrinkles.texture_width = model.wrinkles.texture_height = options.texture_size;
  for (const RegionPlan& r : regions) {
    blend::WrinkleRegion region;
    region.name = r.name;
    region.neutral = scaled(r.neutral);
    for (const auto& [name, line] : r.targets) {
      region.targets[name] = scaled(line);
      paint_wrinkle(model.targets[static_cast<std::size_t>(model.find(name))].texture, region.targets[name], kWrinkleDepth, kWrinkleSigma * s);
    }
    model.wrinkles.regions.push_back(std::move(region));
  }

  if (options.with_visemes) {
    for (const auto& [name, motion, anchor] : std::vector<std::tuple<std::string, Eigen::Vector3f, cv::Point2f>>{
             {"viseme_aa", {0, 0.010f, 0}, {512, 520}}, {"viseme_PP", {0, -0.002f, -0.003f}, {512, 480}}}) {
      Eigen::Matrix3Xf positions = mesh.positions;
      for (int v = 0; v < mesh.vertex_count(); ++v) {
        const float d2 = (pix.col(v) - Eigen::Vector2f(anchor.x, anchor.y)).squaredNorm();
        positions.col(v) += std::exp(-d2 / (2 * 40.0f * 40.0f)) * motion;
      }
      model.targets.push_back(blend::make_face(name, std::move(positions), albedo.clone()));
    }
  }
  return model;
}

}  // namespace facecap::test
