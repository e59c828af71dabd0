#include "facecap/fusion/eyes_and_mouth.h"

#include <cmath>
#include <sstream>

#include "facecap/core/error.h"
#include "facecap/fusion/take_motion.h"

namespace facecap::fusion {
namespace {

// An eyeball's mesh moved with the head of each target.
blend::Part eyeball_part(const std::string& name, const blend::Mesh& mesh, cv::Mat texture, const std::vector<TakeMotion>& motions) {
  blend::Part part{name, mesh, std::move(texture), {}};
  for (const TakeMotion& m : motions) {
    const Eigen::Matrix3f r = m.target_from_neutral_head.rotation.toRotationMatrix().cast<float>();
    part.target_positions.push_back((r * mesh.positions).colwise() + m.target_from_neutral_head.translation.cast<float>());
  }
  return part;
}

}  // namespace

bool EyesAndMouthOptions::IsValid(std::string* error) const {
  std::string why;
  if (!eyes.IsValid(&why)) why = "eyes: " + why;
  else if (!mouth.IsValid(&why)) why = "mouth: " + why;
  if (error) *error = why;
  return why.empty();
}

std::string EyesAndMouthSummary::report() const {
  std::ostringstream out;
  out.precision(3);
  out << "eyeballs " << eye_left.depth_behind_opening() * 1e3 << " / " << eye_right.depth_behind_opening() * 1e3
      << " mm behind the lid openings (left / right), " << eye_left_seen * 100 << "% / " << eye_right_seen * 100
      << "% of their fronts seen in the photo; jaw opens up to " << widest_jaw_opening_deg << " deg";
  return out.str();
}

std::vector<blend::Part> make_eyes_and_mouth(const StandardWireframe& wireframe, const Eigen::Matrix3Xf& neutral,
                                             const std::vector<Eigen::Matrix3Xf>& targets, const cv::Mat& photo,
                                             const CameraModel& camera, const Rigid3d& camera_from_mesh,
                                             const EyesAndMouthOptions& options, EyesAndMouthSummary* summary) {
  if (std::string why; !options.IsValid(&why)) throw Error(ErrorKind::usage, "eyes and mouth options", why);
  std::vector<TakeMotion> motions;
  EyesAndMouthSummary s;
  for (const Eigen::Matrix3Xf& target : targets) {
    motions.push_back(take_motion(wireframe, neutral, target));
    const Rigid3d jaw_in_head = motions.back().target_from_neutral_head.inverse() * motions.back().target_from_neutral_jaw;
    s.widest_jaw_opening_deg = std::max(s.widest_jaw_opening_deg, jaw_in_head.angle() * 180 / M_PI);
  }
  std::vector<blend::Part> parts;
  for (const std::string side : {"eye_left", "eye_right"}) {
    const EyeballPlacement placement = place_eyeball(wireframe, neutral, side, options.eyes);
    const EyeTexture texture = sample_eye_texture(wireframe, neutral, side, placement, photo, camera, camera_from_mesh, options.eyes);
    parts.push_back(eyeball_part(side, eyeball_mesh(placement), texture.texture, motions));
    (side == std::string("eye_left") ? s.eye_left : s.eye_right) = placement;
    (side == std::string("eye_left") ? s.eye_left_seen : s.eye_right_seen) = texture.seen_fraction;
    (side == std::string("eye_left") ? s.iris_left : s.iris_right) = texture.iris;
  }
  parts.push_back(make_mouth_interior(wireframe, neutral, targets, motions, options.mouth));
  if (summary) *summary = s;
  return parts;
}

}  // namespace facecap::fusion
