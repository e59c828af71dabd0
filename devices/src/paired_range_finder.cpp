// pair_range_finder (paired_range_finder.h): a camera that tags its frames with the pattern the
// projector had lit when each frame was triggered.
#include "facecap/devices/paired_range_finder.h"

#include <optional>
#include <vector>

namespace facecap::devices {
namespace {

// Forwards to the shared projector, so that the camera may outlive the handle the caller holds.
class SharedProjector final : public Projector {
 public:
  explicit SharedProjector(std::shared_ptr<Projector> projector) : projector_(std::move(projector)) {}
  ProjectorInfo info() const override { return projector_->info(); }
  void show(const cv::Mat& pattern, int pattern_index) override { projector_->show(pattern, pattern_index); }
  int current_pattern() const override { return projector_->current_pattern(); }
  void blank() override { projector_->blank(); }

 private:
  std::shared_ptr<Projector> projector_;
};

class PairedCamera final : public Camera {
 public:
  PairedCamera(std::unique_ptr<Camera> camera, std::shared_ptr<Projector> projector)
      : camera_(std::move(camera)), projector_(std::move(projector)) {}

  CameraInfo info() const override { return camera_->info(); }
  StreamStats stream_stats() const override { return camera_->stream_stats(); }

 private:
  void set_exposure_us_device(double exposure_us) override { camera_->set_exposure_us(exposure_us); }
  void set_gain_db_device(double gain_db) override { camera_->set_gain_db(gain_db); }
  void set_pixel_format_device(PixelFormat format) override { camera_->set_pixel_format(format); }
  void set_trigger_device(TriggerSource trigger) override {
    camera_->set_trigger(trigger);
    trigger_ = trigger;
  }

  void start_device(int buffer_count) override {
    camera_->start(buffer_count);
    triggered_patterns_.clear();
    first_.reset();
    incomplete_at_start_ = camera_->stream_stats().frames_incomplete;
  }

  Frame next_frame_device(std::chrono::milliseconds timeout) override {
    Frame frame = camera_->next_frame(timeout);
    frame.meta.pattern_index = -1;
    if (trigger_ != TriggerSource::software) return frame;
    // The device's frame counter rises by one per exposure, damaged or not, so it says which
    // trigger a frame answers; damaged frames before the first good one shift it by their count.
    if (!first_) {
      first_ = First{frame.meta.sequence, camera_->stream_stats().frames_incomplete - incomplete_at_start_};
    }
    if (frame.meta.sequence >= first_->sequence) {
      const std::uint64_t ordinal = first_->ordinal + (frame.meta.sequence - first_->sequence);
      if (ordinal < triggered_patterns_.size()) frame.meta.pattern_index = triggered_patterns_[ordinal];
    }
    return frame;
  }

  void stop_device() noexcept override { camera_->stop(); }

  void trigger_software_device() override {
    if (trigger_ == TriggerSource::software) triggered_patterns_.push_back(projector_->current_pattern());
    camera_->trigger_software();
  }

  struct First {
    std::uint64_t sequence = 0;
    std::uint64_t ordinal = 0;
  };
  std::unique_ptr<Camera> camera_;
  std::shared_ptr<Projector> projector_;
  TriggerSource trigger_ = TriggerSource::free_run;
  std::vector<int> triggered_patterns_;  // the lit pattern at each software trigger since start()
  std::optional<First> first_;
  std::uint64_t incomplete_at_start_ = 0;
};

}  // namespace

RangeFinderDevices pair_range_finder(std::unique_ptr<Camera> camera, std::unique_ptr<Projector> projector) {
  std::shared_ptr<Projector> shared(std::move(projector));
  RangeFinderDevices out;
  out.camera = std::make_unique<PairedCamera>(std::move(camera), shared);
  out.projector = std::make_unique<SharedProjector>(shared);
  return out;
}

}  // namespace facecap::devices
