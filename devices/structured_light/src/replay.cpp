// Replay of a recorded raw scan folder as a camera + projector pair.
#include "facecap/structured_light/replay.h"

#include <memory>

#include "facecap/core/error.h"

namespace facecap::structured_light {
namespace {

class ReplayProjector final : public devices::Projector {
 public:
  explicit ReplayProjector(std::shared_ptr<ScanReplay> s) : s_(std::move(s)) {}
  devices::ProjectorInfo info() const override {
    return {s_->uri, "recorded scan (replay)", s_->scan.sequence.width(), s_->scan.sequence.height(), {}};
  }
  void show(const cv::Mat& pattern, int pattern_index) override {
    const PatternSequence& seq = s_->scan.sequence;
    if (pattern_index < 0 || pattern_index >= seq.size())
      throw Error(ErrorKind::inconsistent, s_->uri,
                  "holds patterns 0.." + std::to_string(seq.size() - 1) + ", not " + std::to_string(pattern_index));
    if (pattern.size() != cv::Size(seq.width(), seq.height()) || pattern.type() != CV_8UC1 ||
        cv::norm(pattern, seq.render(pattern_index), cv::NORM_INF) != 0)
      throw Error(ErrorKind::inconsistent, s_->uri,
                  "pattern " + std::to_string(pattern_index) + " differs from the recorded sequence's");
    s_->current = pattern_index;
  }
  int current_pattern() const override { return s_->current; }
  void blank() override { s_->current = -1; }

 private:
  std::shared_ptr<ScanReplay> s_;
};

class ReplayCamera final : public devices::Camera {
 public:
  explicit ReplayCamera(std::shared_ptr<ScanReplay> s) : s_(std::move(s)) {}
  devices::CameraInfo info() const override {
    const cv::Mat& f = s_->scan.images.front();
    const auto fmt = f.depth() == CV_16U ? devices::PixelFormat::mono16 : devices::PixelFormat::mono8;
    return {s_->uri, "facecap", "recorded scan (replay)", "", f.cols, f.rows, {fmt}};
  }

 private:
  void set_exposure_us_device(double) override {}
  void set_gain_db_device(double) override {}
  void set_pixel_format_device(devices::PixelFormat format) override {
    if (format != info().pixel_formats.front())
      throw Error(ErrorKind::unsupported_setting, s_->uri,
                  "replays " + std::string(devices::to_string(info().pixel_formats.front())) + " frames only");
  }
  void set_trigger_device(devices::TriggerSource trigger) override {
    if (trigger == devices::TriggerSource::hardware)
      throw Error(ErrorKind::unsupported_setting, s_->uri, "a replay has no hardware trigger");
    trigger_ = trigger;
  }
  void start_device(int) override { pending_ = false; }
  devices::Frame next_frame_device(std::chrono::milliseconds) override {
    if (trigger_ == devices::TriggerSource::software && !pending_)
      throw Error(ErrorKind::timeout, s_->uri, "no frame: the camera was not triggered");
    pending_ = false;
    if (s_->current < 0) throw Error(ErrorKind::timeout, s_->uri, "no frame: the projector shows no recorded pattern");
    devices::Frame f;
    f.image = s_->scan.images[static_cast<std::size_t>(s_->current)];
    f.meta.sequence = sequence_++;
    f.meta.clock_domain = "replay";
    f.meta.host_arrival_ns = devices::monotonic_now_ns();
    f.meta.device_timestamp_ns = f.meta.host_arrival_ns;
    f.meta.trigger = trigger_;
    f.meta.pixel_format = info().pixel_formats.front();
    f.meta.pattern_index = s_->current;
    return f;
  }
  void stop_device() noexcept override {}
  void trigger_software_device() override { pending_ = true; }

  std::shared_ptr<ScanReplay> s_;
  devices::TriggerSource trigger_ = devices::TriggerSource::free_run;
  bool pending_ = false;
  std::uint64_t sequence_ = 0;
};

}  // namespace

bool is_scan_folder(const std::filesystem::path& dir) {
  std::error_code ec;
  return std::filesystem::is_regular_file(dir / "sequence.json", ec);
}

devices::RangeFinderDevices open_scan_replay(const std::filesystem::path& dir) {
  auto state = std::make_shared<ScanReplay>();
  state->uri = "replay://" + dir.string();
  state->scan = read_scan_frames(dir);
  return open_scan_replay(std::move(state));
}

devices::RangeFinderDevices open_scan_replay(std::shared_ptr<ScanReplay> state) {
  if (!state || state->scan.images.empty())
    throw Error(ErrorKind::internal, state ? state->uri : "scan replay", "a replay pair needs recorded frames");
  devices::RangeFinderDevices d;
  d.camera = std::make_unique<ReplayCamera>(state);
  d.projector = std::make_unique<ReplayProjector>(state);
  return d;
}

devices::RangeFinderDevices open_scan_range_finder(const std::string& uri) {
  const devices::DeviceUri parsed = devices::parse_device_uri(uri);
  if (parsed.backend == "replay" && is_scan_folder(parsed.id)) return open_scan_replay(parsed.id);
  if (parsed.backend == "replay" && !std::filesystem::exists(parsed.id))
    throw Error(ErrorKind::device_not_found, uri, "no such recording folder");
  return devices::open_range_finder(uri);
}

}  // namespace facecap::structured_light
