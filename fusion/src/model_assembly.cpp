#include "facecap/fusion/model_assembly.h"

#include <algorithm>
#include <cmath>

#include "facecap/blend/expressions.h"
#include "facecap/fusion/eyes_and_mouth.h"
#include "facecap/fusion/wrinkle_regions.h"

namespace facecap::fusion {

namespace {

// A fit (the take's photo camera frame) in the model's frame: the rig frame in the neutral's pose.
Eigen::Matrix3Xf in_neutral_pose(const Eigen::Matrix3Xf& in_photo, const Rig& rig, const Rigid3d& neutral_from_take) {
  const Eigen::Matrix4f m = (neutral_from_take * rig.require("photo").rig_from_device).matrix().cast<float>();
  return (m.topLeftCorner<3, 3>() * in_photo).colwise() + m.topRightCorner<3, 1>();
}

// Where the wrinkle finder looks: skin the neutral's photo shows, outside the lids and the lips.
WrinkleFinderOptions wrinkle_options(const BuildOptions& options, const TextureBaker& baker, const BakedTexture& neutral) {
  WrinkleFinderOptions out = options.wrinkles;
  const cv::Mat& regions = baker.texel_regions();
  out.mask = cv::Mat::zeros(regions.size(), CV_8UC1);
  for (int y = 0; y < regions.rows; ++y)
    for (int x = 0; x < regions.cols; ++x) {
      const int r = regions.at<std::uint8_t>(y, x);
      const bool skin = r < kFaceRegionCount && r != int(FaceRegion::eye_left) && r != int(FaceRegion::eye_right) &&
                        r != int(FaceRegion::mouth);
      if (skin && neutral.state.at<std::uint8_t>(y, x) == std::uint8_t(TexelState::seen)) out.mask.at<std::uint8_t>(y, x) = 255;
    }
  out.area_name = [regions](const cv::Point2f& p) {
    const int x = std::clamp(int(std::lround(p.x)), 0, regions.cols - 1), y = std::clamp(int(std::lround(p.y)), 0, regions.rows - 1);
    const int r = regions.at<std::uint8_t>(y, x);
    return r < kFaceRegionCount ? std::string(to_string(FaceRegion(r))) : std::string("wrinkle");
  };
  return out;
}

void add_faces(const AssemblyInputs& in, blend::Model& model) {
  std::vector<Eigen::Matrix3Xf> positions;
  for (const TakeStageResult& take : in.takes)
    positions.push_back(in_neutral_pose(take.fit.mesh.positions, in.rig, take.registration.neutral_from_take));
  model.topology = in.wireframe.mesh;
  model.topology.positions = positions[0];
  model.neutral = blend::make_face(std::string(blend::kNeutral), positions[0], in.takes[0].texture.texture);
  for (std::size_t i = 1; i < in.takes.size(); ++i)
    model.targets.push_back(blend::make_face(in.takes[i].name, positions[i], in.takes[i].texture.texture));
  const std::vector<Eigen::Matrix3Xf> targets(positions.begin() + 1, positions.end());
  const RigDevice& photo = in.rig.require("photo");
  model.parts = make_eyes_and_mouth(in.wireframe, positions[0], targets, in.neutral_photo, photo.model,
                                    photo.rig_from_device.inverse(), in.options.parts);
  model.landmarks = blend::ModelLandmarks{"ibug68", std::vector<int>(in.wireframe.ibug68.begin(), in.wireframe.ibug68.end())};
}

int add_wrinkles(const AssemblyInputs& in, blend::Model& model) {
  std::vector<std::pair<std::string, cv::Mat>> base_faces;
  for (const blend::Face& f : model.targets)
    if (f.kind == blend::TargetKind::base) base_faces.emplace_back(f.name, f.texture);
  const WrinkleFinding found = find_wrinkle_regions(model.neutral.texture, base_faces,
                                                    wrinkle_options(in.options, in.baker, in.takes[0].texture));
  model.wrinkles = found.wrinkles;
  return static_cast<int>(found.wrinkles.regions.size());
}

}  // namespace

AssembledModel assemble_model(AssemblyInputs in, const std::string& subject) {
  AssembledModel out;
  add_faces(in, out.model);
  out.model.subject = subject;
  out.report = std::move(in.report);
  out.report.wrinkle_regions = add_wrinkles(in, out.model);
  for (const TakeStageResult& take : in.takes) out.report.takes.push_back(take.figures);
  out.model.provenance = out.report.provenance();
  return out;
}

}  // namespace facecap::fusion
