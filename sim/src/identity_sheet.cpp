#include "facecap/sim/identity_sheet.h"

#include <opencv2/imgproc.hpp>

#include "seeds.h"

namespace facecap::sim {
namespace {

// The photo's pixels around the brows and eyes (iBUG 17..26, 36..47) and the forehead above
// them (one and a half times as high as brows and eyes are).
cv::Rect forehead_and_eyes(VirtualRig& rig, const FaceState& face, const Rigid3d& pose) {
  const RigDevice& photo = rig.rig().require("photo");
  const Rigid3d photo_from_rig = photo.rig_from_device.inverse();
  std::vector<cv::Point2f> px;
  for (int i = 17; i <= 47; ++i) {
    if (i > 26 && i < 36) continue;
    const auto p = photo.model.project(photo_from_rig * (pose * rig.subject().point(face, face.landmarks[std::size_t(i)])));
    if (p) px.emplace_back(float(p->x()), float(p->y()));
  }
  cv::Rect box = cv::boundingRect(px);
  const int grow_x = box.width / 10, grow_up = box.height * 3 / 2;
  box = cv::Rect(box.x - grow_x, box.y - grow_up, box.width + 2 * grow_x, box.height + grow_up + box.height / 5);
  return box & cv::Rect(0, 0, photo.model.width(), photo.model.height());
}

}  // namespace

cv::Mat identity_sheet(const SimOptions& base, const std::vector<int>& identities, const std::string& expression,
                       int tile_width) {
  const int tile_height = tile_width * 3 / 5;
  std::vector<cv::Mat> tiles;
  for (const int identity : identities) {
    SimOptions o = base;
    o.identity = identity;
    VirtualRig rig(o);
    const Subject& s = rig.subject();
    const FaceState face = s.face(expression);
    const Rigid3d pose = rig.head_pose(0, false);
    const cv::Mat photo = rig.photo(s.surface(face, pose), seed_for(o.seed, kPhoto, 0));
    cv::Mat crop = photo(forehead_and_eyes(rig, face, pose)), tile(tile_height, tile_width, CV_8UC3, cv::Scalar(0, 0, 0));
    if (crop.channels() == 1) cv::cvtColor(crop, crop, cv::COLOR_GRAY2BGR);
    const double scale = std::min(double(tile_width) / crop.cols, double(tile_height) / crop.rows);
    cv::Mat scaled;
    cv::resize(crop, scaled, cv::Size(), scale, scale, cv::INTER_AREA);
    scaled.copyTo(tile(cv::Rect((tile_width - scaled.cols) / 2, (tile_height - scaled.rows) / 2, scaled.cols, scaled.rows)));
    cv::putText(tile, "identity " + std::to_string(identity), cv::Point(4, tile_height - 6), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    tiles.push_back(tile);
  }
  const int cols = std::min<int>(4, int(tiles.size())), rows = (int(tiles.size()) + cols - 1) / cols;
  cv::Mat sheet(rows * tile_height, cols * tile_width, CV_8UC3, cv::Scalar(0, 0, 0));
  for (std::size_t i = 0; i < tiles.size(); ++i)
    tiles[i].copyTo(sheet(cv::Rect(int(i % cols) * tile_width, int(i / cols) * tile_height, tile_width, tile_height)));
  return sheet;
}

}  // namespace facecap::sim
