#include "facecap/fusion/take_stage_result.h"

#include <cstring>
#include <opencv2/imgcodecs.hpp>

#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "facecap/fusion/build_pictures.h"

namespace facecap::fusion {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string png_bytes(const cv::Mat& image, const std::string& name) {
  std::vector<std::uint8_t> bytes;
  if (!cv::imencode(".png", image, bytes)) throw Error(ErrorKind::internal, name, "cannot be encoded as PNG");
  return std::string(bytes.begin(), bytes.end());
}

cv::Mat png_image(const fs::path& path, int flags) {
  const std::string bytes = read_file(path);
  cv::Mat image = cv::imdecode(cv::Mat(1, int(bytes.size()), CV_8U, const_cast<char*>(bytes.data())), flags);
  if (image.empty()) throw Error(ErrorKind::malformed, path.string(), "is not a PNG image");
  return image;
}

// Floats as their bytes: the host is little-endian (x86-64, arm64), as the format says.
std::string float_bytes(const Eigen::Matrix3Xf& m) {
  return std::string(reinterpret_cast<const char*>(m.data()), sizeof(float) * std::size_t(m.size()));
}

json rigid_json(const Rigid3d& r) {
  return {{"rotation_wxyz", {r.rotation.w(), r.rotation.x(), r.rotation.y(), r.rotation.z()}},
          {"translation", {r.translation.x(), r.translation.y(), r.translation.z()}}};
}

// Set field by field: the constructor would normalise the quaternion again, and change its bits.
Rigid3d rigid_from(const json& j) {
  Rigid3d r;
  const json& q = j.at("rotation_wxyz");
  r.rotation = Eigen::Quaterniond(q.at(0).get<double>(), q.at(1).get<double>(), q.at(2).get<double>(), q.at(3).get<double>());
  const json& t = j.at("translation");
  r.translation = {t.at(0).get<double>(), t.at(1).get<double>(), t.at(2).get<double>()};
  return r;
}

json landmarks_json(const FaceLandmarks& l) {
  json points = json::array(), from_operator = json::array();
  for (const cv::Point2d& p : l.points) points.push_back({p.x, p.y});
  for (LandmarkSource s : l.sources) from_operator.push_back(s == LandmarkSource::operator_file);
  return {{"points", points}, {"from_operator", from_operator}};
}

FaceLandmarks landmarks_from(const json& j) {
  FaceLandmarks out;
  for (const json& p : j.at("points")) out.points.emplace_back(p.at(0).get<double>(), p.at(1).get<double>());
  for (const json& s : j.at("from_operator"))
    out.sources.push_back(s.get<bool>() ? LandmarkSource::operator_file : LandmarkSource::detector);
  return out;
}

json figures_json(const TakeBuildFigures& f) {
  return {{"take", f.take}, {"attempt", f.attempt}, {"operator_landmarks", f.operator_landmarks},
          {"landmark_file", f.landmark_file}, {"landmark_residual_px", f.landmark_residual_px},
          {"scan_residual_mm", f.scan_residual_mm}, {"scan_vertices", f.scan_vertices},
          {"photo_scan_motion_deg", f.photo_scan_motion_deg}, {"photo_scan_motion_mm", f.photo_scan_motion_mm},
          {"rigid_area_rms_mm", f.rigid_area_rms_mm}, {"rigid_area_inliers", f.rigid_area_inliers},
          {"neutral_from_take", f.neutral_from_take}, {"neutral_from_take_deg", f.neutral_from_take_deg},
          {"neutral_from_take_mm", f.neutral_from_take_mm}, {"unseen_texture_share", f.unseen_texture_share},
          {"unseen_by_reason", f.unseen_by_reason}, {"depth_coverage", f.depth_coverage}};
}

TakeBuildFigures figures_from(const json& j) {
  TakeBuildFigures f;
  j.at("take").get_to(f.take);
  j.at("attempt").get_to(f.attempt);
  j.at("operator_landmarks").get_to(f.operator_landmarks);
  j.at("landmark_file").get_to(f.landmark_file);
  j.at("landmark_residual_px").get_to(f.landmark_residual_px);
  j.at("scan_residual_mm").get_to(f.scan_residual_mm);
  j.at("scan_vertices").get_to(f.scan_vertices);
  j.at("photo_scan_motion_deg").get_to(f.photo_scan_motion_deg);
  j.at("photo_scan_motion_mm").get_to(f.photo_scan_motion_mm);
  j.at("rigid_area_rms_mm").get_to(f.rigid_area_rms_mm);
  j.at("rigid_area_inliers").get_to(f.rigid_area_inliers);
  j.at("neutral_from_take").get_to(f.neutral_from_take);
  j.at("neutral_from_take_deg").get_to(f.neutral_from_take_deg);
  j.at("neutral_from_take_mm").get_to(f.neutral_from_take_mm);
  j.at("unseen_texture_share").get_to(f.unseen_texture_share);
  j.at("unseen_by_reason").get_to(f.unseen_by_reason);
  j.at("depth_coverage").get_to(f.depth_coverage);
  return f;
}

Eigen::Matrix3Xf read_positions(const fs::path& path, int vertices) {
  const std::string bytes = read_file(path);
  if (bytes.size() != sizeof(float) * 3 * std::size_t(vertices))
    throw Error(ErrorKind::malformed, path.string(), "does not hold 3 floats per vertex of the wireframe");
  Eigen::Matrix3Xf out(3, vertices);
  std::memcpy(out.data(), bytes.data(), bytes.size());
  return out;
}

std::vector<VertexSource> read_sources(const fs::path& path, int vertices) {
  const std::string bytes = read_file(path);
  if (bytes.size() != std::size_t(vertices)) throw Error(ErrorKind::malformed, path.string(), "does not hold a byte per vertex");
  std::vector<VertexSource> out;
  for (char b : bytes) out.push_back(static_cast<VertexSource>(b));
  return out;
}

}  // namespace

std::vector<StageFile> take_result_files(const TakeStageResult& take, const cv::Mat& photo, const CameraModel& camera) {
  std::string sources;
  for (VertexSource s : take.fit.sources) sources.push_back(static_cast<char>(s));
  std::vector<bool> from_operator;
  for (LandmarkSource s : take.landmarks.sources) from_operator.push_back(s == LandmarkSource::operator_file);
  const cv::Mat fit = draw_fit_over_photo(photo, take.landmarks.points, from_operator, take.fit.mesh, camera);
  const AlignedDepth& depth = take.registration.depth;
  return {{"positions.f32", float_bytes(take.fit.mesh.positions)},
          {"vertex_sources.u8", sources},
          {"texture.png", png_bytes(take.texture.texture, "texture")},
          {"texel_states.png", png_bytes(take.texture.state, "texel states")},
          {"fit.png", png_bytes(fit, "fit picture")},
          {"depth.png", png_bytes(draw_registered_depth(depth.depth, depth.filled), "depth picture")}};
}

json take_result_json(const TakeStageResult& take) {
  return {{"landmarks", landmarks_json(take.landmarks)},
          {"photo_from_scan", rigid_json(take.registration.photo_scan.photo_from_scan)},
          {"neutral_from_take", rigid_json(take.registration.neutral_from_take)},
          {"figures", figures_json(take.figures)}};
}

TakeStageResult read_take_result(const fs::path& dir, const json& record, const StandardWireframe& wireframe) {
  try {
    const json& r = record.at("result");
    TakeStageResult out;
    out.figures = figures_from(r.at("figures"));
    out.name = out.figures.take;
    out.landmarks = landmarks_from(r.at("landmarks"));
    out.registration.take = out.name;
    out.registration.photo_scan.photo_from_scan = rigid_from(r.at("photo_from_scan"));
    out.registration.neutral_from_take = rigid_from(r.at("neutral_from_take"));
    out.fit.mesh = wireframe.mesh;
    out.fit.mesh.positions = read_positions(dir / "positions.f32", wireframe.vertex_count());
    blend::compute_normals(out.fit.mesh.positions, out.fit.mesh.triangles, &out.fit.mesh.normals);
    out.fit.sources = read_sources(dir / "vertex_sources.u8", wireframe.vertex_count());
    out.texture.texture = png_image(dir / "texture.png", cv::IMREAD_COLOR);
    out.texture.state = png_image(dir / "texel_states.png", cv::IMREAD_GRAYSCALE);
    return out;
  } catch (const nlohmann::json::exception& e) {
    throw Error(ErrorKind::malformed, (dir / "stage.json").string(), e.what());
  }
}

}  // namespace facecap::fusion
