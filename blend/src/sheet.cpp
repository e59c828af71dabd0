#include "facecap/blend/sheet.h"

#include <cmath>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "facecap/blend/geometry.h"
#include "facecap/blend/model.h"
#include "facecap/core/error.h"

namespace facecap::blend {
namespace {

std::string weight_text(float w) {
  std::ostringstream out;
  out << w;
  return out.str();
}

void put_label(cv::Mat& image, const std::string& text, cv::Point origin, double scale) {
  cv::putText(image, text, origin, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(235, 235, 235), 1, cv::LINE_AA);
}

}  // namespace

std::vector<render::TexturedMesh> with_parts(const Mesh& face, const cv::Mat& texture, const std::vector<Mesh>& parts, const Model& model) {
  std::vector<render::TexturedMesh> scene{{&face, &texture}};
  for (std::size_t i = 0; i < parts.size(); ++i) scene.push_back({&parts[i], &model.parts[i].texture});
  return scene;
}

std::vector<SheetEntry> default_sheet_entries(const Model& model) {
  std::vector<SheetEntry> entries;
  const std::vector<float> zero(model.targets.size(), 0.0f);
  entries.push_back({"neutral", zero});
  std::vector<int> bases;
  for (std::size_t i = 0; i < model.targets.size(); ++i) {
    if (model.targets[i].kind != TargetKind::base) continue;
    bases.push_back(static_cast<int>(i));
    SheetEntry e{model.targets[i].name, zero};
    e.weights[i] = 1.0f;
    entries.push_back(std::move(e));
  }
  // Mixtures a face makes together: surprise, a smile's eyes, disgust, a grimace.
  const std::vector<std::vector<std::pair<std::string, float>>> canonical = {
      {{"brow_raise", 0.5f}, {"eyes_wide", 0.5f}},
      {{"cheek_raise", 0.7f}, {"mouth_stretch", 0.4f}},
      {{"brow_knit", 0.6f}, {"nose_wrinkle", 0.5f}, {"upper_lip_raise", 0.3f}},
      {{"brow_knit", 0.4f}, {"mouth_corner_depress", 0.8f}},
  };
  for (const auto& mix : canonical) {
    SheetEntry e{"", zero};
    bool all = true;
    for (const auto& [name, w] : mix) {
      const int i = model.find(name);
      if (i < 0) { all = false; break; }
      e.weights[static_cast<std::size_t>(i)] = w;
      e.label += (e.label.empty() ? "" : " + ") + name + " " + weight_text(w);
    }
    if (all) entries.push_back(std::move(e));
  }
  // A model with other names still gets mixtures: consecutive base faces at one half.
  for (std::size_t k = 0; entries.size() < bases.size() + 3 && k + 1 < bases.size(); k += 2) {
    SheetEntry e{"", zero};
    for (int i : {bases[k], bases[k + 1]}) {
      e.weights[static_cast<std::size_t>(i)] = 0.5f;
      e.label += (e.label.empty() ? "" : " + ") + model.targets[static_cast<std::size_t>(i)].name + " 0.5";
    }
    entries.push_back(std::move(e));
  }
  return entries;
}

bool SheetOptions::IsValid(std::string* error) const {
  std::string why;
  if (cell_size < 32 || cell_size > 2048) why = "cell_size must be 32 to 2048 pixels";
  else if (methods.empty()) why = "no texture method to show";
  else if (!texture.IsValid(&why)) {
  } else if (!render.IsValid(&why)) {
  }
  if (error) *error = why;
  return why.empty();
}

CameraModel scale_camera(const CameraModel& camera, int max_side) {
  const double s = static_cast<double>(max_side) / std::max(camera.width(), camera.height());
  CameraModel::Params p = camera.params();
  p[CameraModel::kFx] *= s;
  p[CameraModel::kFy] *= s;
  p[CameraModel::kCx] = s * (p[CameraModel::kCx] + 0.5) - 0.5;
  p[CameraModel::kCy] = s * (p[CameraModel::kCy] + 0.5) - 0.5;
  return CameraModel(std::max(1, static_cast<int>(std::lround(camera.width() * s))),
                     std::max(1, static_cast<int>(std::lround(camera.height() * s))), p);
}

cv::Mat make_contact_sheet(const Model& model, const std::vector<SheetEntry>& entries, const SheetOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(ErrorKind::usage, "sheet options", why);
  const GeometryBlender geometry(model);
  Rigid3d pose = options.camera_from_model;
  CameraModel camera;
  if (options.camera) {
    camera = scale_camera(*options.camera, options.cell_size);
  } else {
    camera = render::framing_camera(model.neutral_mesh(), options.cell_size, options.cell_size, &pose);
  }
  const int cell_w = camera.width(), cell_h = camera.height();
  const int label_w = 300, header_h = 36;
  const int cols = static_cast<int>(options.methods.size());
  cv::Mat sheet(header_h + cell_h * static_cast<int>(entries.size()), label_w + cell_w * cols, CV_8UC3, cv::Scalar(24, 24, 24));
  for (int c = 0; c < cols; ++c) {
    put_label(sheet, std::string(to_string(options.methods[static_cast<std::size_t>(c)])), {label_w + c * cell_w + 8, 24}, 0.7);
  }
  Mesh mesh;
  for (std::size_t r = 0; r < entries.size(); ++r) {
    geometry.blend(entries[r].weights, &mesh);
    const std::vector<Mesh> parts = geometry.blend_parts(entries[r].weights);
    const int y = header_h + static_cast<int>(r) * cell_h;
    // Long mixture labels wrap at " + ".
    std::string rest = entries[r].label;
    int line = 0;
    while (!rest.empty() && line < 4) {
      const std::size_t cut = rest.find(" + ");
      put_label(sheet, rest.substr(0, cut), {8, y + 24 + 20 * line}, 0.5);
      rest = cut == std::string::npos ? "" : rest.substr(cut + 3);
      ++line;
    }
    for (int c = 0; c < cols; ++c) {
      TextureBlendOptions topt = options.texture;
      topt.method = options.methods[static_cast<std::size_t>(c)];
      const cv::Mat texture = blend_texture(model, entries[r].weights, topt);
      const cv::Mat view = render::render_meshes(with_parts(mesh, texture, parts, model), camera, pose, options.render);
      view.copyTo(sheet(cv::Rect(label_w + c * cell_w, y, cell_w, cell_h)));
    }
  }
  return sheet;
}

}  // namespace facecap::blend
