#include "facecap/sim/backend.h"

#include <charconv>
#include <memory>
#include <opencv2/imgproc.hpp>

#include "facecap/core/error.h"
#include "facecap/core/image_size.h"
#include "facecap/devices/backend.h"
#include "facecap/sim/virtual_rig.h"

namespace facecap::sim {
namespace {

using devices::Camera;
using devices::CameraInfo;
using devices::DeviceUri;
using devices::Frame;
using devices::PixelFormat;
using devices::TriggerSource;

// The scene the devices of one URI share: the rig, what stands in front of it, the lit pattern.
class SimWorld {
 public:
  SimWorld(const DeviceUri& uri) : uri_(uri.to_string()) {
    SimOptions o;
    for (const auto& [key, value] : uri.params) {
      if (key == "seed") {
        o.seed = parse_number(key, value);
      } else if (key == "size") {
        const cv::Size size = parse_image_size(value, uri_ + " size", 16, 8192);
        o.rig.set_camera_size(size.width, size.height);
      } else if (key == "target") {
        if (value != "face" && value != "plane" && value != "board")
          throw Error(ErrorKind::usage, uri_, "target must be face, plane or board");
        target_ = value;
      } else if (key == "expression") {
        expression_ = value;
      } else if (key == "noise") {
        if (value != "0" && value != "1") throw Error(ErrorKind::usage, uri_, "noise must be 0 or 1");
        o.set_noise(value == "1");
      } else {
        throw Error(ErrorKind::usage, uri_, "unknown option '" + key + "' (seed, size, target, expression, noise)");
      }
    }
    rig_ = std::make_unique<VirtualRig>(o);
    if (target_ == "face") rig_->subject().face(expression_);  // an unknown name fails at open, not mid-stream
    const CameraModel& p = rig_->rig().require("range_projector").model;
    pattern_ = cv::Mat(p.height(), p.width(), CV_8U, cv::Scalar(0));
  }

  static std::uint64_t parse_number(const std::string& key, const std::string& value) {
    std::uint64_t v = 0;
    const auto r = std::from_chars(value.data(), value.data() + value.size(), v);
    if (r.ec != std::errc() || r.ptr != value.data() + value.size()) throw Error(ErrorKind::usage, key, "not a number: " + value);
    return v;
  }

  const std::string& uri() const { return uri_; }
  VirtualRig& rig() { return *rig_; }

  const Surface& surface() {
    if (surface_.positions.empty()) {
      if (target_ == "plane") {
        surface_ = rig_->plane_surface();
      } else if (target_ == "board") {
        surface_ = rig_->board_surface(rig_->board_poses().front(), 0);
      } else {
        const Subject& s = rig_->subject();
        surface_ = s.surface(s.face(expression_), rig_->head_pose(0, false));
      }
    }
    return surface_;
  }

  cv::Mat photo(std::uint64_t seed, bool colour, double exposure_scale) {
    const Surface& s = surface();
    PhotoOptions po = rig_->options().photo;
    po.colour = colour;
    po.exposure *= exposure_scale;
    return render_photo(rig_->photo_view(), rig_->rig().require("photo").rig_from_device, s, po, seed);
  }

  cv::Mat range(std::uint64_t seed) {
    if (!scan_) scan_ = std::make_unique<ProjectedScan>(rig_->projected_scan(surface()));
    return scan_->frame(pattern_, seed);
  }

  void show(const cv::Mat& pattern, int index) {
    const CameraModel& p = rig_->rig().require("range_projector").model;
    if (pattern.type() != CV_8UC1 || pattern.cols != p.width() || pattern.rows != p.height())
      throw Error(ErrorKind::unsupported_setting, uri_,
                  "the projector shows 8-bit grey " + std::to_string(p.width()) + "x" + std::to_string(p.height()) +
                      " images only");
    pattern.copyTo(pattern_);
    pattern_index_ = index;
  }
  void blank() {
    pattern_.setTo(0);
    pattern_index_ = -1;
  }
  int pattern_index() const { return pattern_index_; }

 private:
  std::string uri_;
  std::unique_ptr<VirtualRig> rig_;
  std::string target_ = "face";
  std::string expression_ = "neutral";
  Surface surface_;
  std::unique_ptr<ProjectedScan> scan_;
  cv::Mat pattern_;
  int pattern_index_ = -1;
};

class SimCamera : public Camera {
 public:
  SimCamera(std::shared_ptr<SimWorld> world, bool range) : world_(std::move(world)), range_(range) {
    format_ = range ? PixelFormat::mono8 : PixelFormat::bgr8;
  }

  CameraInfo info() const override {
    const CameraModel& m = world_->rig().rig().require(range_ ? "range_camera" : "photo").model;
    CameraInfo i;
    i.uri = world_->uri();
    i.vendor = "facecap";
    i.model = range_ ? "virtual range camera" : "virtual still camera";
    i.serial = "sim-" + std::to_string(world_->rig().options().seed) + (range_ ? "-range" : "-photo");
    i.sensor_width = m.width();
    i.sensor_height = m.height();
    i.pixel_formats = range_ ? std::vector<PixelFormat>{PixelFormat::mono8, PixelFormat::mono16}
                             : std::vector<PixelFormat>{PixelFormat::bgr8, PixelFormat::mono8};
    return i;
  }

  void set_exposure_us(double us) override {
    if (!(us >= 10 && us <= 1e7)) throw Error(ErrorKind::unsupported_setting, world_->uri(), "exposure must be 10 us..10 s");
    exposure_us_ = us;
  }
  void set_gain_db(double db) override {
    if (!(db >= 0 && db <= 24)) throw Error(ErrorKind::unsupported_setting, world_->uri(), "gain must be 0..24 dB");
    gain_db_ = db;
  }
  void set_pixel_format(PixelFormat f) override {
    const auto formats = info().pixel_formats;
    if (std::find(formats.begin(), formats.end(), f) == formats.end())
      throw Error(ErrorKind::unsupported_setting, world_->uri(), "pixel format " + std::string(devices::to_string(f)));
    format_ = f;
  }
  void set_trigger(TriggerSource t) override {
    if (t == TriggerSource::hardware) throw Error(ErrorKind::unsupported_setting, world_->uri(), "no hardware trigger line");
    trigger_ = t;
  }
  void start(int buffer_count) override {
    if (buffer_count < 1) throw Error(ErrorKind::unsupported_setting, world_->uri(), "need at least one buffer");
    streaming_ = true;
    triggers_ = 0;
  }
  Frame next_frame(std::chrono::milliseconds) override {
    if (!streaming_) throw Error(ErrorKind::usage, world_->uri(), "next_frame() before start()");
    if (trigger_ == TriggerSource::software) {
      // No trigger, no exposure: a real camera would time out.
      if (triggers_ == 0) throw Error(ErrorKind::timeout, world_->uri(), "no software trigger was sent");
      --triggers_;
    }
    Frame f;
    const std::uint64_t seed = mix_seed(mix_seed(world_->rig().options().seed, range_ ? 11 : 12), sequence_);
    const double scale = exposure_us_ / 10000.0 * std::pow(10.0, gain_db_ / 20.0);
    if (range_) {
      cv::Mat img = world_->range(seed);
      if (format_ == PixelFormat::mono16) img.convertTo(img, CV_16U, 257.0);
      f.image = img;
    } else {
      f.image = world_->photo(seed, format_ == PixelFormat::bgr8, scale);
    }
    f.meta.sequence = sequence_;
    f.meta.device_timestamp_ns = static_cast<std::int64_t>(sequence_) * 33'333'333;
    f.meta.clock_domain = "sim";
    f.meta.host_arrival_ns = devices::monotonic_now_ns();
    f.meta.exposure_us = exposure_us_;
    f.meta.gain_db = gain_db_;
    f.meta.trigger = trigger_;
    f.meta.pixel_format = format_;
    f.meta.pattern_index = range_ ? world_->pattern_index() : -1;
    ++sequence_;
    return f;
  }
  void stop() override { streaming_ = false; }
  void trigger_software() override {
    if (trigger_ == TriggerSource::software) ++triggers_;
  }

 private:
  std::shared_ptr<SimWorld> world_;
  bool range_;
  PixelFormat format_;
  TriggerSource trigger_ = TriggerSource::free_run;
  double exposure_us_ = 10000, gain_db_ = 0;
  bool streaming_ = false;
  int triggers_ = 0;
  std::uint64_t sequence_ = 0;
};

class SimProjector : public devices::Projector {
 public:
  explicit SimProjector(std::shared_ptr<SimWorld> world) : world_(std::move(world)) {}
  devices::ProjectorInfo info() const override {
    const CameraModel& p = world_->rig().rig().require("range_projector").model;
    return {world_->uri(), "virtual DLP projector", p.width(), p.height(), std::chrono::microseconds(0)};
  }
  void show(const cv::Mat& pattern, int index) override { world_->show(pattern, index); }
  int current_pattern() const override { return world_->pattern_index(); }
  void blank() override { world_->blank(); }

 private:
  std::shared_ptr<SimWorld> world_;
};

class SimBackend : public devices::Backend {
 public:
  std::string scheme() const override { return "sim"; }
  std::vector<devices::DeviceListing> enumerate() override {
    return {{"sim://rig", devices::DeviceRole::camera, "facecap virtual still camera"},
            {"sim://rig", devices::DeviceRole::range_finder, "facecap virtual range finder (camera + projector)"},
            {"sim://rig", devices::DeviceRole::projector, "facecap virtual projector"}};
  }
  std::unique_ptr<Camera> open_camera(const DeviceUri& uri) override {
    return std::make_unique<SimCamera>(world(uri), false);
  }
  std::unique_ptr<devices::Projector> open_projector(const DeviceUri& uri) override {
    return std::make_unique<SimProjector>(world(uri));
  }
  devices::RangeFinderDevices open_range_finder(const DeviceUri& uri) override {
    auto w = world(uri);
    return {std::make_unique<SimCamera>(w, true), std::make_unique<SimProjector>(w)};
  }

 private:
  static std::shared_ptr<SimWorld> world(const DeviceUri& uri) {
    if (uri.id != "rig") throw Error(ErrorKind::device_not_found, uri.to_string(), "the sim backend has only sim://rig");
    return std::make_shared<SimWorld>(uri);
  }
};

}  // namespace

void register_sim_backend() { devices::register_backend(std::make_unique<SimBackend>()); }

}  // namespace facecap::sim
