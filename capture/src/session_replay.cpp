#include "facecap/capture/session_replay.h"

#include "facecap/capture/calibration_captures.h"
#include "facecap/core/error.h"
#include "facecap/core/image_io.h"
#include "facecap/devices/uri.h"
#include "facecap/session/session_layout.h"

namespace facecap::capture {
namespace fs = std::filesystem;
namespace {

fs::path session_dir(const std::string& uri) { return devices::parse_device_uri(uri).id; }

devices::PixelFormat format_of(const cv::Mat& image) {
  if (image.type() == CV_16UC1) return devices::PixelFormat::mono16;
  return image.channels() == 3 ? devices::PixelFormat::bgr8 : devices::PixelFormat::mono8;
}

// The still camera of the replay: every frame is the photo of the attempt loaded last.
class ReplayedPhotoCamera final : public devices::Camera {
 public:
  ReplayedPhotoCamera(std::string uri, std::shared_ptr<cv::Mat> photo) : uri_(std::move(uri)), photo_(std::move(photo)) {}

  devices::CameraInfo info() const override {
    return {uri_, "facecap", "recorded session (replay)", "", photo_->cols, photo_->rows, {format_of(*photo_)}};
  }

 private:
  // The recorded photo is what it is: settings are accepted and change nothing, as the range
  // finder's replay does (structured_light/replay.h).
  void set_exposure_us_device(double) override {}
  void set_gain_db_device(double) override {}
  void set_pixel_format_device(devices::PixelFormat format) override {
    if (format != format_of(*photo_))
      throw Error(ErrorKind::unsupported_setting, uri_,
                  "the session's photos are " + std::string(devices::to_string(format_of(*photo_))));
  }
  void set_trigger_device(devices::TriggerSource trigger) override {
    if (trigger == devices::TriggerSource::hardware)
      throw Error(ErrorKind::unsupported_setting, uri_, "a replay has no hardware trigger");
  }
  void start_device(int) override {}
  void stop_device() noexcept override {}
  void trigger_software_device() override {}
  devices::Frame next_frame_device(std::chrono::milliseconds) override {
    devices::Frame f;
    f.image = photo_->clone();
    f.meta.sequence = sequence_++;
    f.meta.clock_domain = "replay";
    f.meta.host_arrival_ns = devices::monotonic_now_ns();
    f.meta.device_timestamp_ns = f.meta.host_arrival_ns;
    f.meta.pixel_format = format_of(*photo_);
    return f;
  }

  std::string uri_;
  std::shared_ptr<cv::Mat> photo_;
  std::uint64_t sequence_ = 0;
};

// The recorded attempt `attempt` of `take`, or the device error that says why there is none.
const session::AttemptRecord& recorded_attempt(const session::Session& s, const std::string& uri, const std::string& take,
                                               int attempt) {
  const session::TakeState* state = s.take(take);
  if (!state) throw Error(ErrorKind::device_not_found, uri, "the recorded session has no take '" + take + "'");
  for (const auto& a : state->attempts) {
    if (a.number != attempt) continue;
    if (a.status == session::AttemptStatus::failed)
      throw Error(ErrorKind::disconnected, uri,
                  "attempt " + std::to_string(attempt) + " of " + take + " failed when it was recorded: " + a.failure);
    return a;
  }
  throw Error(ErrorKind::device_not_found, uri,
              "the replay has run out: " + take + " was recorded in " + std::to_string(state->attempts.size()) +
                  " attempt(s), attempt " + std::to_string(attempt) + " is asked for");
}

}  // namespace

bool is_session_replay_uri(const std::string& uri) {
  if (uri.rfind("replay://", 0) != 0) return false;
  std::error_code ec;
  return fs::is_regular_file(session_dir(uri) / session::kManifestFile, ec);
}

// Loads what the recorders are about to capture: a take's recorded attempt, or a board pose of
// the calibration captures `calibration` (empty for takes).
class SessionReplay::Hooks final : public CaptureHooks {
 public:
  Hooks(SessionReplay& replay, std::string calibration) : replay_(replay), calibration_(std::move(calibration)) {}

  void before_attempt(const std::string& name, int, int attempt) override {
    if (calibration_.empty()) {
      const session::AttemptRecord& a = recorded_attempt(replay_.recorded_, replay_.uri_, name, attempt);
      const fs::path dir = replay_.recorded_.dir / a.folder;
      replay_.load(dir / "photo.png", dir / "scan");
      return;
    }
    const fs::path pose = replay_.calibration_captures(calibration_) / "poses" / name;
    if (!fs::is_directory(pose))
      throw Error(ErrorKind::device_not_found, replay_.uri_, "the recorded " + calibration_ + " has no pose " + name);
    replay_.load(pose / "photo.png", pose / "range");
  }

 private:
  SessionReplay& replay_;
  std::string calibration_;
};

SessionReplay::SessionReplay(const std::string& uri)
    : uri_(uri), photo_(std::make_shared<cv::Mat>()), scan_(std::make_shared<structured_light::ScanReplay>()) {
  if (!is_session_replay_uri(uri)) throw Error(ErrorKind::device_not_found, uri, "no session folder there");
  recorded_ = session::read_session(session_dir(uri));
  const session::AttemptRecord* first = nullptr;
  for (const auto& take : recorded_.takes)
    for (const auto& a : take.attempts)
      if (!first && a.status == session::AttemptStatus::committed) first = &a;
  if (!first) throw Error(ErrorKind::device_not_found, uri, "the recorded session holds no committed attempt");
  load(recorded_.dir / first->folder / "photo.png", recorded_.dir / first->folder / "scan");
  scan_->uri = uri;
  photo_camera_ = std::make_unique<ReplayedPhotoCamera>(uri, photo_);
  range_ = structured_light::open_scan_replay(scan_);
  takes_ = std::make_unique<Hooks>(*this, "");
}

SessionReplay::~SessionReplay() = default;

void SessionReplay::load(const fs::path& photo, const fs::path& scan) {
  *photo_ = read_image(photo);
  scan_->scan = structured_light::read_scan_frames(scan);
  scan_->current = -1;
}

RigDevices SessionReplay::devices() const { return {photo_camera_.get(), range_.camera.get(), range_.projector.get()}; }

CaptureHooks& SessionReplay::take_hooks() { return *takes_; }

CaptureHooks& SessionReplay::board_hooks(const std::string& name) {
  boards_ = std::make_unique<Hooks>(*this, name);
  return *boards_;
}

structured_light::PatternSequence SessionReplay::sequence() const { return scan_->scan.sequence; }

fs::path SessionReplay::calibration_captures(const std::string& name) const {
  const auto captures = recorded_.calibration_dir(name);
  if (!captures) throw Error(ErrorKind::device_not_found, uri_, "the recorded session has no " + name + " captures");
  return *captures;
}

calib::BoardSpec SessionReplay::board(const std::string& name) const {
  return calib::read_board_file(calibration_captures(name) / "board.yaml");
}

structured_light::PatternSequence SessionReplay::board_sequence(const std::string& name) const {
  return structured_light::read_scan_frames(calibration_captures(name) / "poses" / calibration_pose_name(0) / "range")
      .sequence;
}

}  // namespace facecap::capture
