#include "facecap/sim/world.h"

#include "facecap/core/error.h"
#include "seeds.h"

namespace facecap::sim {

SimWorld::SimWorld(VirtualRig& rig, std::string uri) : rig_(&rig), uri_(std::move(uri)) {
  const CameraModel& p = rig_->rig().require("range_projector").model;
  pattern_ = cv::Mat(p.height(), p.width(), CV_8U, cv::Scalar(0));
  restart_noise(SimSensor::photo, mix_seed(rig_->options().seed, kPhotoFrames));
  restart_noise(SimSensor::range, mix_seed(rig_->options().seed, kRangeFrames));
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

void SimWorld::restart_noise(SimSensor sensor, std::uint64_t stream, std::uint64_t first_frame) {
  noise_[static_cast<int>(sensor)] = {stream, first_frame};
}

std::uint64_t SimWorld::next_noise_seed(SimSensor sensor) {
  NoiseStream& s = noise_[static_cast<int>(sensor)];
  return mix_seed(s.seed, s.next_frame++);
}

cv::Mat SimWorld::photo(std::uint64_t seed, bool colour, double exposure_scale) {
  PhotoOptions po = rig_->options().photo;
  po.colour = colour;
  po.exposure *= exposure_scale;
  return render_photo(rig_->photo_view(), rig_->rig().require("photo").rig_from_device, staged_surface(), po, seed);
}

cv::Mat SimWorld::range(std::uint64_t seed, double exposure_scale) {
  if (!scan_ || scan_exposure_ != exposure_scale) {
    scan_ = std::make_unique<ProjectedScan>(rig_->projected_scan(staged_surface(), exposure_scale));
    scan_exposure_ = exposure_scale;
  }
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
