#include "rig_shots.h"

#include "facecap/sim/virtual_rig.h"

namespace facecap::test {

std::vector<RigShot> render_rig_shots(int width, int height, const std::vector<std::string>& expressions, int skin) {
  sim::SimOptions o;
  o.rig.set_camera_size(width, height);
  o.skin = skin;
  sim::VirtualRig vr(o);
  const sim::Subject& subject = vr.subject();
  const RigDevice& cam = vr.rig().require("photo");
  const Rigid3d photo_from_rig = cam.rig_from_device.inverse();
  std::vector<RigShot> shots;
  for (std::size_t k = 0; k < expressions.size(); ++k) {
    RigShot s;
    s.expression = expressions[k];
    const sim::FaceState face = subject.face(s.expression);
    const Rigid3d pose = vr.head_pose(int(k), false);
    const sim::Surface surface = subject.surface(face, pose);
    s.photo = vr.photo(surface, 1 + k);
    s.visible = vr.sees("photo", surface, face.landmarks);
    double depth = 0;
    for (std::size_t i = 0; i < face.landmarks.size(); ++i) {
      const Eigen::Vector3d p = photo_from_rig * (pose * subject.point(face, face.landmarks[i]));
      const auto px = cam.model.project(p);
      s.truth.emplace_back(px ? px->x() : -1, px ? px->y() : -1);
      if (!px) s.visible[i] = false;
      depth += p.z() / double(face.landmarks.size());
    }
    s.mm_per_px = depth / cam.model.fx() * 1000;
    shots.push_back(std::move(s));
  }
  return shots;
}

}  // namespace facecap::test
