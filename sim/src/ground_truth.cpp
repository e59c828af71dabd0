#include "facecap/sim/ground_truth.h"

#include <cstring>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <sstream>

#include "facecap/core/file_io.h"
#include "facecap/sim/identity.h"

namespace facecap::sim {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json point_json(const Eigen::Vector3d& p) { return json::array({p.x(), p.y(), p.z()}); }

json pixel_json(const CameraModel& model, const Rigid3d& device_from_rig, const Eigen::Vector3d& p) {
  const auto px = model.project(device_from_rig * p);
  if (!px || !model.in_image(*px)) return nullptr;
  return json::array({px->x(), px->y()});
}

// The skin one subdivision level down from the rendered one, and the mouth's inside (the
// Surface's last vertices), with the triangles that index them.
struct TruthMesh {
  int coarse_vertices = 0, skin_vertices = 0;
  Eigen::Matrix3Xi triangles;

  explicit TruthMesh(const Subject& s) : skin_vertices(s.rest_mesh().vertex_count()) {
    const Eigen::Matrix3Xi& coarse = s.coarse_triangles();
    const Eigen::Matrix3Xi& mouth = s.mouth_mesh().triangles;
    coarse_vertices = coarse.maxCoeff() + 1;
    triangles.resize(3, coarse.cols() + mouth.cols());
    triangles << coarse, (mouth.array() + coarse_vertices).matrix();
  }
  Eigen::Matrix3Xf points(const Surface& surface) const {
    const Eigen::Matrix3Xf& all = surface.mesh.positions;
    Eigen::Matrix3Xf pts(3, coarse_vertices + all.cols() - skin_vertices);
    pts << all.leftCols(coarse_vertices), all.rightCols(all.cols() - skin_vertices);
    return pts;
  }
};

json landmarks_json(VirtualRig& rig, const FaceState& face, const Rigid3d& at_photo, const Rigid3d& at_scan,
                    const Surface& photo_surface, const Surface& scan_surface) {
  const Subject& s = rig.subject();
  const RigDevice& photo_dev = rig.rig().require("photo");
  const RigDevice& range_dev = rig.rig().require("range_camera");
  const Rigid3d photo_from_rig = photo_dev.rig_from_device.inverse(), range_from_rig = range_dev.rig_from_device.inverse();
  json lm = {{"format", "facecap-landmarks"}, {"version", 1}, {"scheme", "ibug68"}, {"frame", "rig"},
             {"photo", {{"points", json::array()}, {"pixels", json::array()}, {"visible", json::array()}}},
             {"scan", {{"points", json::array()}, {"range_pixels", json::array()}, {"visible", json::array()}}}};
  const std::vector<bool> photo_sees = rig.sees("photo", photo_surface, face.landmarks);
  const std::vector<bool> range_sees = rig.sees("range_camera", scan_surface, face.landmarks);
  for (std::size_t k = 0; k < face.landmarks.size(); ++k) {
    const Eigen::Vector3d head = s.point(face, face.landmarks[k]);
    const Eigen::Vector3d rp = at_photo * head, rs = at_scan * head;
    lm["photo"]["points"].push_back(point_json(rp));
    lm["photo"]["pixels"].push_back(pixel_json(photo_dev.model, photo_from_rig, rp));
    lm["photo"]["visible"].push_back(bool(photo_sees[k]));
    lm["scan"]["points"].push_back(point_json(rs));
    lm["scan"]["range_pixels"].push_back(pixel_json(range_dev.model, range_from_rig, rs));
    lm["scan"]["visible"].push_back(bool(range_sees[k]));
  }
  return lm;
}

json wrinkles_json(VirtualRig& rig, const FaceState& face, const Rigid3d& at_photo) {
  const Subject& s = rig.subject();
  const RigDevice& photo_dev = rig.rig().require("photo");
  const Rigid3d photo_from_rig = photo_dev.rig_from_device.inverse();
  json wr = {{"format", "facecap-wrinkles"}, {"version", 1}, {"frame", "rig"}, {"expression", face.expression},
             {"polylines", json::array()}};
  for (const WrinklePolyline& w : face.wrinkles) {
    json line = {{"region", w.region}, {"points", json::array()}, {"pixels", json::array()}};
    for (const SurfacePoint& p : w.points) {
      const Eigen::Vector3d rp = at_photo * s.point(face, p);
      line["points"].push_back(point_json(rp));
      line["pixels"].push_back(pixel_json(photo_dev.model, photo_from_rig, rp));
    }
    wr["polylines"].push_back(line);
  }
  return wr;
}

json pose_json(const Rigid3d& rig_from_head) {
  const Eigen::Matrix3d r = rig_from_head.rotation.toRotationMatrix();
  json rows = json::array();
  for (int i = 0; i < 3; ++i) rows.push_back(json::array({r(i, 0), r(i, 1), r(i, 2)}));
  return {{"rotation", rows}, {"translation", point_json(rig_from_head.translation)}};
}

}  // namespace

void write_surface_ply(const fs::path& path, const Eigen::Matrix3Xf& pts, const Eigen::Matrix3Xi& tris) {
  std::ostringstream header;
  header << "ply\nformat binary_little_endian 1.0\ncomment facecap virtual rig ground truth, rig frame, metres\n"
         << "element vertex " << pts.cols() << "\nproperty float x\nproperty float y\nproperty float z\n"
         << "element face " << tris.cols() << "\nproperty list uchar int vertex_indices\nend_header\n";
  std::string bytes = header.str();
  const std::size_t start = bytes.size(), vertex_bytes = static_cast<std::size_t>(pts.cols()) * 12;
  bytes.resize(start + vertex_bytes + static_cast<std::size_t>(tris.cols()) * 13);
  char* p = bytes.data() + start;
  std::memcpy(p, pts.data(), vertex_bytes);  // x, y, z per vertex; x86-64 and aarch64 are little-endian
  p += vertex_bytes;
  for (Eigen::Index t = 0; t < tris.cols(); ++t) {
    *p++ = 3;
    std::memcpy(p, tris.col(t).data(), 12);
    p += 12;
  }
  write_file_atomic(path, bytes);
}

std::string format_board_pose(const Rigid3d& rig_from_board) {
  cv::FileStorage fs_out(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  fs_out << "format" << "facecap-board-pose";
  fs_out << "version" << 1;
  cv::Mat m(4, 4, CV_64F);
  const Eigen::Matrix4d e = rig_from_board.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m.at<double>(r, c) = e(r, c);
  fs_out << "rig_from_board" << m;
  return fs_out.releaseAndGetString();
}

std::string format_head_pose(const Rigid3d& at_photo, const Rigid3d& at_scan) {
  const json pose = {{"format", "facecap-head-pose"}, {"version", 1}, {"frame", "rig"},
                     {"photo", {{"rig_from_head", pose_json(at_photo)}}},
                     {"scan", {{"rig_from_head", pose_json(at_scan)}}}};
  return pose.dump(1) + "\n";
}

std::string format_subject_truth(const Subject& subject) {
  const FaceState neutral = subject.face("neutral");
  std::vector<Eigen::Vector3f> landmarks;
  for (const SurfacePoint& p : neutral.landmarks) landmarks.push_back(subject.point(neutral, p).cast<float>());
  const Proportions measured = measure_proportions(landmarks);
  json proportions = json::object();
  for (int k = 0; k < kProportionCount; ++k) {
    const ProportionRange& r = adult_ranges()[std::size_t(k)];
    proportions[r.name] = {{"mm", measured[std::size_t(k)]}, {"landmarks", r.landmarks}, {"adult_range_mm", {r.low_mm, r.high_mm}}};
  }
  const json out = {{"format", "facecap-sim-subject"}, {"version", 1}, {"identity", subject.identity()},
                    {"proportions", proportions}};
  return out.dump(1) + "\n";
}

void write_take_truth(VirtualRig& rig, const FaceState& face, const Rigid3d& at_photo, const Rigid3d& at_scan,
                      const Surface& photo_surface, const Surface& scan_surface, const fs::path& dir) {
  const TruthMesh mesh(rig.subject());
  write_surface_ply(dir / "surface.ply", mesh.points(photo_surface), mesh.triangles);
  write_surface_ply(dir / "surface_scan.ply", mesh.points(scan_surface), mesh.triangles);
  write_file_atomic(dir / "landmarks.json",
                    landmarks_json(rig, face, at_photo, at_scan, photo_surface, scan_surface).dump(1) + "\n");
  write_file_atomic(dir / "wrinkles.json", wrinkles_json(rig, face, at_photo).dump(1) + "\n");
  write_file_atomic(dir / "head_pose.json", format_head_pose(at_photo, at_scan));
}

}  // namespace facecap::sim
