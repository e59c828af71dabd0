#include "facecap/sim/world.h"

#include "facecap/core/error.h"

namespace facecap::sim {

SimWorld::SimWorld(VirtualRig& rig, std::string uri) : rig_(&rig), uri_(std::move(uri)) {
  const CameraModel& p = rig_->rig().require("range_projector").model;
  pattern_ = cv::Mat(p.height(), p.width(), CV_8U, cv::Scalar(0));
}

SimWorld::SimWorld(std::unique_ptr<VirtualRig> rig, std::string uri) : SimWorld(*rig, std::move(uri)) {
  owned_ = std::move(rig);
}

SimWorld::~SimWorld() = default;

void SimWorld::stage(Surface surface) {
  surface_ = std::move(surface);
  scan_.reset();
}

const Surface& SimWorld::staged_surface() const {
  if (!staged()) throw Error(ErrorKind::internal, uri_, "nothing is staged in front of the virtual rig");
  return surface_;
}

cv::Mat SimWorld::photo(std::uint64_t seed, bool colour, double exposure_scale) {
  PhotoOptions po = rig_->options().photo;
  po.colour = colour;
  po.exposure *= exposure_scale;
  return render_photo(rig_->photo_view(), rig_->rig().require("photo").rig_from_device, staged_surface(), po, seed);
}

cv::Mat SimWorld::range(std::uint64_t seed) {
  if (!scan_) scan_ = std::make_unique<ProjectedScan>(rig_->projected_scan(staged_surface()));
  return scan_->frame(pattern_, seed);
}

void SimWorld::show(const cv::Mat& pattern, int index) {
  if (pattern.type() != CV_8UC1 || pattern.size() != pattern_.size())
    throw Error(ErrorKind::unsupported_setting, uri_,
                "the projector shows 8-bit grey " + std::to_string(pattern_.cols) + "x" + std::to_string(pattern_.rows) +
                    " images only");
  pattern.copyTo(pattern_);
  pattern_index_ = index;
}

void SimWorld::blank() {
  pattern_.setTo(0);
  pattern_index_ = -1;
}

}  // namespace facecap::sim
