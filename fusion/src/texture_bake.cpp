#include "facecap/fusion/texture_bake.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "facecap/blend/render/gbuffer.h"
#include "facecap/core/error.h"
#include "facecap/fusion/texture_fill.h"
#include "lens_reach.h"

namespace facecap::fusion {
namespace {

using blend::render::ScreenVertex;
using internal::monotonic_radius_squared;
using internal::within_lens;

constexpr std::uint8_t kNoRegion = 255;
// The occlusion test's slope allowance, in photo pixels: the bilinear lookup reads pixels up to one
// pixel away from the projection, where a slanted surface is nearer or farther than the texel.
constexpr double kSlopePixels = 1.5;

// The layout in texel space: texel (x, y) has its centre at uv ((x + 0.5) / N, (y + 0.5) / N). All
// vertices at one depth, so the rasteriser's barycentric coordinates are the affine ones of the UV
// triangle.
blend::render::GBuffer rasterize_layout(const blend::Mesh& mesh, int size) {
  std::vector<ScreenVertex> screen(static_cast<std::size_t>(mesh.vertex_count()));
  for (int v = 0; v < mesh.vertex_count(); ++v) {
    screen[static_cast<std::size_t>(v)] = {mesh.uvs(0, v) * static_cast<float>(size) - 0.5f,
                                           mesh.uvs(1, v) * static_cast<float>(size) - 0.5f, 1.0f};
  }
  return blend::render::rasterize_gbuffer(screen, mesh.triangles, size, size);
}

// The region of each texel's nearest corner (largest barycentric weight).
cv::Mat texel_regions_of(const blend::render::GBuffer& g, const blend::Mesh& mesh, const std::vector<FaceRegion>& regions) {
  cv::Mat out(g.triangle.size(), CV_8U, cv::Scalar(kNoRegion));
  for (int y = 0; y < out.rows; ++y) {
    for (int x = 0; x < out.cols; ++x) {
      const int t = g.triangle.at<int>(y, x);
      if (t < 0) continue;
      const cv::Vec3f b = g.bary.at<cv::Vec3f>(y, x);
      const int k = b[0] >= b[1] && b[0] >= b[2] ? 0 : (b[1] >= b[2] ? 1 : 2);
      out.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(regions[static_cast<std::size_t>(mesh.triangles(k, t))]);
    }
  }
  return out;
}

// The mesh's depth as the photo camera sees it: vertices through the full lens model, triangles by
// blend's rasteriser (straight edges between the distorted corners). A vertex beyond the lens's
// fold (max_radius_squared) is out of view, so its triangles cannot hide anything.
cv::Mat photo_depth(const Eigen::Matrix3Xf& positions, const Eigen::Matrix3Xi& triangles, const CameraModel& camera,
                    double max_radius_squared) {
  std::vector<ScreenVertex> screen(static_cast<std::size_t>(positions.cols()));
  for (Eigen::Index v = 0; v < positions.cols(); ++v) {
    const double point[3] = {positions(0, v), positions(1, v), positions(2, v)};
    double pixel[2] = {0, 0};
    const bool in_view = within_lens(point[0], point[1], point[2], max_radius_squared) &&
                         CameraModel::project(camera.params().data(), point, pixel);
    screen[static_cast<std::size_t>(v)] = {static_cast<float>(pixel[0]), static_cast<float>(pixel[1]),
                                           in_view ? 1.0f / positions(2, v) : 0.0f};
  }
  return blend::render::rasterize_gbuffer(screen, triangles, camera.width(), camera.height()).depth;
}

// What one bake needs per texel, shared by the rows the threads classify.
struct TakeView {
  const Eigen::Matrix3Xf& positions;
  Eigen::Matrix3Xf normals;
  const Eigen::Matrix3Xi& triangles;
  const CameraModel& camera;
  cv::Mat depth;
  double cos_limit = 0, tan_limit = 0;
  double tolerance = 0;
  double max_radius_squared = 0;  // monotonic_radius_squared(camera)
};

// Seen, occluded or off_image, from the four photo pixels the bilinear lookup at `pixel` reads: a
// nearer surface at any of them hides the texel; a pixel where the mesh is not drawn at all puts it
// at the mesh's outline, where the lookup would mix in what lies beyond the mesh.
TexelState footprint_state(const TakeView& view, double z, const Eigen::Vector2d& pixel, double tan_view) {
  const double allowance = view.tolerance + kSlopePixels * z / view.camera.fx() * std::min(tan_view, view.tan_limit);
  const int x0 = static_cast<int>(std::floor(pixel.x())), y0 = static_cast<int>(std::floor(pixel.y()));
  TexelState state = TexelState::seen;
  for (int y = std::max(y0, 0); y <= std::min(y0 + 1, view.depth.rows - 1); ++y) {
    for (int x = std::max(x0, 0); x <= std::min(x0 + 1, view.depth.cols - 1); ++x) {
      const float depth = view.depth.at<float>(y, x);
      if (depth < z - allowance) return TexelState::occluded;
      if (!std::isfinite(depth)) state = TexelState::off_image;
    }
  }
  return state;
}

// The state of one texel at barycentric `bary` on triangle `t`, and where the photo shows it.
TexelState classify(const TakeView& view, int t, const cv::Vec3f& bary, Eigen::Vector2d* pixel) {
  const Eigen::Vector3i tri = view.triangles.col(t);
  const Eigen::Vector3f pa = view.positions.col(tri[0]), pb = view.positions.col(tri[1]), pc = view.positions.col(tri[2]);
  const Eigen::Vector3d p = blend::render::mix_corners<Eigen::Vector3f>(bary, pa, pb, pc).cast<double>();
  // Counter-clockwise seen from outside: the face normal points out of the surface.
  const Eigen::Vector3d face_normal = (pb - pa).cross(pc - pa).cast<double>();
  if (face_normal.dot(p) >= 0) return TexelState::back_facing;
  const Eigen::Vector3d normal = blend::render::mix_corners<Eigen::Vector3f>(bary, view.normals.col(tri[0]), view.normals.col(tri[1]),
                                                                              view.normals.col(tri[2]))
                                     .cast<double>()
                                     .normalized();
  const double cos_view = -normal.dot(p) / p.norm();
  if (!(cos_view >= view.cos_limit)) return TexelState::grazing;
  const std::optional<Eigen::Vector2d> projected = view.camera.project(p);
  if (!within_lens(p.x(), p.y(), p.z(), view.max_radius_squared) || !projected || projected->x() < 0 || projected->y() < 0 || projected->x() > view.camera.width() - 1 ||
      projected->y() > view.camera.height() - 1)
    return TexelState::off_image;
  *pixel = *projected;
  const double tan_view = std::sqrt(std::max(0.0, 1 - cos_view * cos_view)) / cos_view;
  return footprint_state(view, p.z(), *pixel, tan_view);
}

void check_neutral(const BakedTexture* neutral, int size) {
  if (!neutral) return;
  if (neutral->texture.type() != CV_8UC3 || neutral->texture.cols != size || neutral->texture.rows != size)
    throw Error(ErrorKind::inconsistent, "neutral texture", "must be 8-bit colour, " + std::to_string(size) + "x" + std::to_string(size));
  if (!neutral->state.empty() && (neutral->state.type() != CV_8U || neutral->state.size() != neutral->texture.size()))
    throw Error(ErrorKind::inconsistent, "neutral texture", "its texel states must be 8-bit, of the texture's size");
}

cv::Mat colour_photo(const cv::Mat& photo, const CameraModel& camera) {
  if (photo.depth() != CV_8U || (photo.channels() != 1 && photo.channels() != 3))
    throw Error(ErrorKind::inconsistent, "photo", "must be 8-bit BGR or grey");
  if (photo.cols != camera.width() || photo.rows != camera.height()) {
    throw Error(ErrorKind::inconsistent, "photo",
                "is " + std::to_string(photo.cols) + "x" + std::to_string(photo.rows) + ", the camera " +
                    std::to_string(camera.width()) + "x" + std::to_string(camera.height()));
  }
  if (photo.channels() == 3) return photo;
  cv::Mat bgr;
  cv::cvtColor(photo, bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

cv::Mat state_is(const cv::Mat& state, TexelState s) { return state == static_cast<int>(s); }

cv::Mat unseen_mask(const cv::Mat& state) { return state > static_cast<int>(TexelState::seen); }

// Per texel its state and, where seen, the photo pixel that shows it; then the photo read there.
void sample_photo(const TakeView& view, const cv::Mat& bgr, const cv::Mat& texel_triangle, const cv::Mat& texel_bary,
                  BakedTexture* out) {
  const cv::Size size = texel_triangle.size();
  out->state = cv::Mat(size, CV_8U, cv::Scalar(static_cast<int>(TexelState::no_surface)));
  cv::Mat map_x(size, CV_32F, cv::Scalar(-1)), map_y(size, CV_32F, cv::Scalar(-1));
  cv::parallel_for_(cv::Range(0, size.height), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      for (int x = 0; x < size.width; ++x) {
        const int t = texel_triangle.at<int>(y, x);
        if (t < 0) continue;
        Eigen::Vector2d pixel(-1, -1);
        const TexelState s = classify(view, t, texel_bary.at<cv::Vec3f>(y, x), &pixel);
        out->state.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(s);
        if (s != TexelState::seen) continue;
        map_x.at<float>(y, x) = static_cast<float>(pixel.x());
        map_y.at<float>(y, x) = static_cast<float>(pixel.y());
      }
    }
  });
  cv::remap(bgr, out->texture, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0, 0, 0));
  out->texture.setTo(cv::Scalar(0, 0, 0), ~state_is(out->state, TexelState::seen));
}

// The take's correction against the neutral, fitted on texels of the correction regions that both
// saw, and applied to every texel.
void correct_colours(const cv::Mat& texel_region, const TextureBakeOptions& options, const BakedTexture& neutral,
                     BakedTexture* out) {
  cv::Mat rigid_skin = cv::Mat::zeros(texel_region.size(), CV_8U);
  for (FaceRegion r : options.correction_regions) rigid_skin |= texel_region == static_cast<int>(r);
  rigid_skin &= state_is(out->state, TexelState::seen);
  if (!neutral.state.empty()) rigid_skin &= state_is(neutral.state, TexelState::seen);
  out->colour = fit_colour_correction(out->texture, neutral.texture, rigid_skin, options.colour_fit);
  apply_colour_correction(out->colour, &out->texture);
}

// Unseen texels from the neutral, or for the neutral itself from the seen texels around them.
void fill_unseen(const BakedTexture* neutral, BakedTexture* out) {
  const cv::Mat unseen = unseen_mask(out->state);
  if (neutral) {
    neutral->texture.copyTo(out->texture, unseen);
    out->summary.filled_from_neutral = cv::countNonZero(unseen);
  } else {
    fill_from_surroundings(&out->texture, state_is(out->state, TexelState::seen), unseen);
    out->summary.filled_from_surroundings = cv::countNonZero(unseen);
  }
}

void count_states(const cv::Mat& state, BakeSummary* s) {
  s->seen = cv::countNonZero(state_is(state, TexelState::seen));
  s->back_facing = cv::countNonZero(state_is(state, TexelState::back_facing));
  s->grazing = cv::countNonZero(state_is(state, TexelState::grazing));
  s->off_image = cv::countNonZero(state_is(state, TexelState::off_image));
  s->occluded = cv::countNonZero(state_is(state, TexelState::occluded));
  s->surface_texels = s->seen + s->back_facing + s->grazing + s->off_image + s->occluded;
}

}  // namespace

bool TextureBakeOptions::IsValid(std::string* error) const {
  std::string why;
  if (texture_size < 16 || texture_size > 8192) why = "texture_size must be 16 to 8192";
  else if (!(max_view_angle_deg > 0 && max_view_angle_deg < 90)) why = "max_view_angle_deg must be between 0 and 90";
  else if (!(occlusion_tolerance_m >= 0 && occlusion_tolerance_m < 1)) why = "occlusion_tolerance_m must be 0 to 1 m";
  else if (gutter_px < 0 || gutter_px > 64) why = "gutter_px must be 0 to 64";
  else if (colour_correction && correction_regions.empty()) why = "correction_regions is empty";
  else colour_fit.IsValid(&why);
  if (error) *error = why;
  return why.empty();
}

std::string BakeSummary::report() const {
  std::ostringstream out;
  const double all = std::max(1L, surface_texels);
  out << surface_texels << " texels of surface: " << 100.0 * seen / all << " % seen, " << 100.0 * back_facing / all
      << " % back-facing, " << 100.0 * grazing / all << " % grazing, " << 100.0 * off_image / all << " % off the photo, "
      << 100.0 * occluded / all << " % occluded; " << filled_from_neutral << " filled from the neutral, "
      << filled_from_surroundings << " from their surroundings; " << seconds * 1e3 << " ms";
  return out.str();
}

TextureBaker::TextureBaker(const StandardWireframe& wireframe, const TextureBakeOptions& options) : options_(options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(ErrorKind::usage, "texture bake options", why);
  if (why = wireframe.validate(); !why.empty()) throw Error(ErrorKind::inconsistent, "standard wireframe", why);
  vertex_count_ = wireframe.vertex_count();
  triangles_ = wireframe.mesh.triangles;
  const blend::render::GBuffer g = rasterize_layout(wireframe.mesh, options.texture_size);
  texel_triangle_ = g.triangle;
  texel_bary_ = g.bary;
  texel_region_ = texel_regions_of(g, wireframe.mesh, wireframe.vertex_regions);
}

BakedTexture TextureBaker::bake(const Eigen::Matrix3Xf& positions, const cv::Mat& photo, const CameraModel& camera,
                                const BakedTexture* neutral) const {
  const auto start = std::chrono::steady_clock::now();
  if (positions.cols() != vertex_count_ || !positions.allFinite())
    throw Error(ErrorKind::inconsistent, "mesh", "positions must be finite, one per wireframe vertex");
  if (const std::string why = camera.validate(); !why.empty()) throw Error(ErrorKind::inconsistent, "photo camera", why);
  check_neutral(neutral, options_.texture_size);
  const cv::Mat bgr = colour_photo(photo, camera);

  const double limit = options_.max_view_angle_deg * M_PI / 180;
  const double max_radius_squared = monotonic_radius_squared(camera);
  TakeView view{.positions = positions,
                .normals = {},
                .triangles = triangles_,
                .camera = camera,
                .depth = photo_depth(positions, triangles_, camera, max_radius_squared),
                .cos_limit = std::cos(limit),
                .tan_limit = std::tan(limit),
                .tolerance = options_.occlusion_tolerance_m,
                .max_radius_squared = max_radius_squared};
  blend::compute_normals(positions, triangles_, &view.normals);

  BakedTexture out;
  sample_photo(view, bgr, texel_triangle_, texel_bary_, &out);
  if (neutral && options_.colour_correction) correct_colours(texel_region_, options_, *neutral, &out);
  fill_unseen(neutral, &out);
  add_gutter(&out.texture, out.state != static_cast<int>(TexelState::no_surface), options_.gutter_px);
  count_states(out.state, &out.summary);
  out.summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

BakedTexture TextureBaker::bake(const Eigen::Matrix3Xf& rig_positions, const cv::Mat& photo, const Rig& rig,
                                const BakedTexture* neutral) const {
  const RigDevice& device = rig.require("photo");
  const Rigid3d camera_from_rig = device.rig_from_device.inverse();
  const Eigen::Matrix3f rotation = camera_from_rig.rotation.toRotationMatrix().cast<float>();
  const Eigen::Matrix3Xf positions = (rotation * rig_positions).colwise() + camera_from_rig.translation.cast<float>();
  return bake(positions, photo, device.model, neutral);
}

}  // namespace facecap::fusion
