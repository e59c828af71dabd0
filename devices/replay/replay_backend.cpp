// replay://DIR: a recording (recording.h) or a plain folder of frames played back as a camera.
//
// Deterministic by construction: frames come from files in a fixed order, with the metadata that
// was recorded; nothing depends on the host clock unless `realtime=1` asks for the original pace.
#include <algorithm>
#include <sstream>
#include <thread>

#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "facecap/core/image_io.h"
#include "facecap/devices/recording.h"

namespace facecap::devices {
namespace fs = std::filesystem;
namespace {

struct ReplayFrame {
  fs::path file;
  int width = 0;   // 0: not known in advance (plain folders)
  int height = 0;
  int type = -1;   // OpenCV type, -1: not known in advance
  FrameMetadata meta;
};

int cv_type_for(const std::string& name, const std::string& subject) {
  if (name == "mono8") return CV_8UC1;
  if (name == "mono16") return CV_16UC1;
  if (name == "bgr8") return CV_8UC3;
  throw Error(ErrorKind::malformed, subject, "unknown image_type '" + name + "'");
}

bool flag_param(const DeviceUri& uri, const std::string& key) {
  const std::string v = uri.param(key, "0");
  if (v == "1" || v == "true" || v == "on") return true;
  if (v == "0" || v == "false" || v == "off") return false;
  throw Error(ErrorKind::usage, uri.to_string(), key + " must be 0 or 1");
}

std::vector<fs::path> pngs_in(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (entry.is_regular_file() && ext == ".png") out.push_back(entry.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

class ReplayCamera final : public Camera {
 public:
  explicit ReplayCamera(const DeviceUri& uri) : subject_(uri.to_string()), dir_(uri.id) {
    realtime_ = flag_param(uri, "realtime");
    loop_ = flag_param(uri, "loop");
    std::error_code ec;
    if (!fs::is_directory(dir_, ec)) {
      throw Error(ErrorKind::device_not_found, subject_, "no recording folder at " + dir_.string());
    }
    if (fs::exists(dir_ / "recording.json")) load_recording();
    else load_plain_folder();
    if (frames_.empty()) throw Error(ErrorKind::device_not_found, subject_, "the recording holds no frames");
    info_.uri = subject_;
  }

  CameraInfo info() const override { return info_; }

  StreamStats stream_stats() const override { return stats_; }

 private:
  void set_exposure_us_device(double) override {
    throw Error(ErrorKind::unsupported_setting, subject_, "a replay cannot change the recorded exposure");
  }
  void set_gain_db_device(double) override {
    throw Error(ErrorKind::unsupported_setting, subject_, "a replay cannot change the recorded gain");
  }
  void set_pixel_format_device(PixelFormat format) override {
    if (frames_[0].meta.pixel_format != format) {
      throw Error(ErrorKind::unsupported_setting, subject_,
                  "the recording was made in " + std::string(to_string(frames_[0].meta.pixel_format)));
    }
  }
  // Frames come on demand anyway, so every trigger mode is honoured as recorded.
  void set_trigger_device(TriggerSource) override {}
  // Frames are read on demand: there is no stream to set up or tear down.
  void start_device(int) override {}
  void stop_device() noexcept override {}
  void trigger_software_device() override {}

  Frame next_frame_device(std::chrono::milliseconds) override {
    if (next_ >= frames_.size()) {
      if (!loop_) {
        throw Error(ErrorKind::timeout, subject_,
                    "end of the recording after " + std::to_string(frames_.size()) + " frames");
      }
      next_ = 0;
      previous_arrival_.reset();
    }
    const ReplayFrame& f = frames_[next_];
    Frame frame;
    frame.image = read_image(f.file);
    if ((f.width > 0 && (frame.image.cols != f.width || frame.image.rows != f.height)) ||
        (f.type >= 0 && frame.image.type() != f.type)) {
      throw Error(ErrorKind::malformed, f.file.string(), "image does not match its entry in frames.jsonl");
    }
    frame.meta = f.meta;
    if (f.type < 0) {  // a plain folder: the format is what the file holds
      frame.meta.pixel_format = frame.image.type() == CV_16UC1  ? PixelFormat::mono16
                                : frame.image.type() == CV_8UC3 ? PixelFormat::bgr8
                                                                : PixelFormat::mono8;
      if (frame.image.type() != CV_8UC1 && frame.image.type() != CV_16UC1 && frame.image.type() != CV_8UC3) {
        throw Error(ErrorKind::malformed, f.file.string(), "a replayed frame must be 8/16-bit grey or 8-bit colour");
      }
    }
    if (realtime_) {
      if (previous_arrival_ && f.meta.host_arrival_ns > *previous_arrival_) {
        std::this_thread::sleep_for(std::chrono::nanoseconds(f.meta.host_arrival_ns - *previous_arrival_));
      }
      previous_arrival_ = f.meta.host_arrival_ns;
    }
    ++next_;
    ++stats_.frames_delivered;
    return frame;
  }

  void load_recording() {
    const fs::path manifest_path = dir_ / "recording.json";
    nlohmann::json manifest;
    try {
      manifest = nlohmann::json::parse(read_file(manifest_path, 1 << 20));
    } catch (const nlohmann::json::exception& e) {
      throw Error(ErrorKind::malformed, manifest_path.string(), std::string("not JSON: ") + e.what());
    }
    try {
      if (manifest.at("format").get<std::string>() != kRecordingFormat) {
        throw Error(ErrorKind::malformed, manifest_path.string(), "format is not facecap-recording");
      }
      if (manifest.at("version").get<int>() != kRecordingVersion) {
        throw Error(ErrorKind::unsupported_version, manifest_path.string(),
                    "recording version " + manifest.at("version").dump() + " (this build reads version 1)");
      }
      const auto& cam = manifest.at("camera");
      info_.vendor = cam.value("vendor", "");
      info_.model = cam.value("model", "");
      info_.serial = cam.value("serial", "");
      info_.sensor_width = cam.value("sensor_width", 0);
      info_.sensor_height = cam.value("sensor_height", 0);
      for (const auto& f : cam.value("pixel_formats", nlohmann::json::array())) {
        info_.pixel_formats.push_back(pixel_format_from_string(f.get<std::string>()));
      }
    } catch (const nlohmann::json::exception& e) {
      throw Error(ErrorKind::malformed, manifest_path.string(), e.what());
    }
    const fs::path index_path = dir_ / "frames.jsonl";
    std::istringstream lines(read_file(index_path));
    int line_number = 0;
    for (std::string line; std::getline(lines, line);) {
      ++line_number;
      if (line.empty()) continue;
      const std::string where = index_path.string() + ":" + std::to_string(line_number);
      try {
        const auto j = nlohmann::json::parse(line);
        ReplayFrame f;
        const auto file = j.at("file").get<std::string>();
        const fs::path rel(file);
        if (rel.is_absolute() || file.find("..") != std::string::npos) {
          throw Error(ErrorKind::malformed, where, "frame file must be inside the recording");
        }
        f.file = dir_ / rel;
        f.width = j.at("width").get<int>();
        f.height = j.at("height").get<int>();
        f.type = cv_type_for(j.at("image_type").get<std::string>(), where);
        f.meta = frame_metadata_from_json(j);
        frames_.push_back(std::move(f));
      } catch (const nlohmann::json::exception& e) {
        throw Error(ErrorKind::malformed, where, e.what());
      } catch (const Error& e) {
        if (e.kind() == ErrorKind::malformed && e.subject() == where) throw;
        throw Error(ErrorKind::malformed, where, e.problem());
      }
    }
  }

  // A folder of frames and no index: a raw scan folder (SCAN/frames/000.png...) or plain PNGs.
  void load_plain_folder() {
    std::vector<fs::path> files = pngs_in(dir_ / "frames");
    if (files.empty()) files = pngs_in(dir_);
    for (std::size_t i = 0; i < files.size(); ++i) {
      ReplayFrame f;
      f.file = files[i];
      f.meta.sequence = i;
      f.meta.pattern_index = static_cast<int>(i);
      f.meta.clock_domain = "replay";
      frames_.push_back(std::move(f));
    }
    info_.model = "replay of " + dir_.filename().string();
  }

  std::string subject_;
  fs::path dir_;
  bool realtime_ = false;
  bool loop_ = false;
  CameraInfo info_;
  std::vector<ReplayFrame> frames_;
  std::size_t next_ = 0;
  std::optional<std::int64_t> previous_arrival_;
  StreamStats stats_;
};

class ReplayBackend final : public Backend {
 public:
  std::string scheme() const override { return "replay"; }
  std::vector<DeviceListing> enumerate() override { return {}; }
  std::unique_ptr<Camera> open_camera(const DeviceUri& uri) override { return std::make_unique<ReplayCamera>(uri); }
};

}  // namespace

std::unique_ptr<Backend> make_replay_backend() { return std::make_unique<ReplayBackend>(); }

}  // namespace facecap::devices
