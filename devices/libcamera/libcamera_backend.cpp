// libcamera:// backend (libcamera_backend.h).
//
// Threads: libcamera completes requests on its own thread; the requestCompleted handler only
// moves the request into a queue under a mutex, and next_frame() converts and requeues it on the
// caller's thread.
#include "facecap/devices/libcamera_backend.h"

#include <sys/mman.h>

#include <cmath>
#include <condition_variable>
#include <deque>
#include <future>
#include <libcamera/libcamera.h>
#include <libcamera/logging.h>
#include <mutex>
#include <spdlog/spdlog.h>
#include <thread>

#include "facecap/core/error.h"
#include "facecap/devices/pixel_convert.h"

namespace facecap::devices {
namespace {

namespace lc = libcamera;
using namespace std::chrono_literals;

constexpr auto kManagerStartLimit = 2s;

struct FormatPair {
  PixelFormat ours;
  lc::PixelFormat theirs;
};
// libcamera follows DRM fourccs: its RGB888 is stored B, G, R in memory (our bgr8), BGR888 is R, G, B.
const FormatPair kFormats[] = {{PixelFormat::mono8, lc::formats::R8},       {PixelFormat::yuyv, lc::formats::YUYV},
                               {PixelFormat::mjpeg, lc::formats::MJPEG},    {PixelFormat::bgr8, lc::formats::RGB888},
                               {PixelFormat::rgb8, lc::formats::BGR888},    {PixelFormat::bayer_rg8, lc::formats::SRGGB8},
                               {PixelFormat::bayer_gr8, lc::formats::SGRBG8}, {PixelFormat::bayer_gb8, lc::formats::SGBRG8},
                               {PixelFormat::bayer_bg8, lc::formats::SBGGR8}};

std::optional<PixelFormat> from_lc(const lc::PixelFormat& f) {
  for (const auto& p : kFormats)
    if (p.theirs == f) return p.ours;
  return std::nullopt;
}

class LibcameraCamera final : public Camera {
 public:
  LibcameraCamera(std::shared_ptr<lc::Camera> camera, const DeviceUri& uri)
      : camera_(std::move(camera)), subject_(uri.to_string()) {
    if (camera_->acquire() != 0) throw Error(ErrorKind::device_busy, subject_, "the camera is in use");
    camera_->disconnected.connect(this, &LibcameraCamera::on_disconnected);
    info_.uri = subject_;
    info_.model = camera_->properties().get(lc::properties::Model).value_or(camera_->id());
    if (const auto size = camera_->properties().get(lc::properties::PixelArraySize)) {
      info_.sensor_width = static_cast<int>(size->width);
      info_.sensor_height = static_cast<int>(size->height);
    }
    if (auto config = camera_->generateConfiguration({lc::StreamRole::StillCapture}); config && !config->empty()) {
      for (const auto& f : config->at(0).formats().pixelformats())
        if (auto ours = from_lc(f)) info_.pixel_formats.push_back(*ours);
    }
  }

  ~LibcameraCamera() override {
    release_stream();
    camera_->disconnected.disconnect(this);
    camera_->release();
  }

  CameraInfo info() const override { return info_; }

  StreamStats stream_stats() const override { return stats_; }

 private:
  void set_exposure_us_device(double exposure_us) override {
    controls_.set(lc::controls::AeEnable, false);
    controls_.set(lc::controls::ExposureTime, static_cast<std::int32_t>(std::lround(exposure_us)));
    exposure_us_ = exposure_us;
  }
  void set_gain_db_device(double gain_db) override {
    controls_.set(lc::controls::AeEnable, false);
    controls_.set(lc::controls::AnalogueGain, static_cast<float>(std::pow(10.0, gain_db / 20.0)));
    gain_db_ = gain_db;
  }
  void set_pixel_format_device(PixelFormat format) override {
    if (std::find(info_.pixel_formats.begin(), info_.pixel_formats.end(), format) == info_.pixel_formats.end()) {
      throw Error(ErrorKind::unsupported_setting, subject_, "the camera does not offer " + std::string(to_string(format)));
    }
    format_ = format;
  }
  void set_trigger_device(TriggerSource trigger) override {
    if (trigger == TriggerSource::hardware) {
      throw Error(ErrorKind::unsupported_setting, subject_, "libcamera has no hardware trigger control");
    }
    trigger_ = trigger;
  }

  void start_device(int buffer_count) override {
    if (disconnected_) throw Error(ErrorKind::disconnected, subject_, "disconnected");
    try {
      configure(buffer_count);
      allocate_requests();
      camera_->requestCompleted.connect(this, &LibcameraCamera::on_completed);
      if (camera_->start(&controls_) != 0) throw Error(ErrorKind::device_busy, subject_, "cannot start the camera");
      running_ = true;
      for (auto& r : requests_) camera_->queueRequest(r.get());
    } catch (...) {
      release_stream();  // the base stays idle, so nothing of this start may remain
      throw;
    }
  }

  Frame next_frame_device(std::chrono::milliseconds timeout) override {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      lc::Request* request = nullptr;
      {
        std::unique_lock lock(mutex_);
        if (!cv_.wait_until(lock, deadline, [&] { return !completed_.empty() || disconnected_; })) {
          throw Error(ErrorKind::timeout, subject_, "no complete frame within " + std::to_string(timeout.count()) + " ms");
        }
        if (disconnected_) throw Error(ErrorKind::disconnected, subject_, "disconnected: the camera went away");
        request = completed_.front();
        completed_.pop_front();
      }
      std::optional<Frame> frame = take(request);
      request->reuse(lc::Request::ReuseBuffers);
      camera_->queueRequest(request);
      if (frame) return std::move(*frame);
    }
  }

  void stop_device() noexcept override { release_stream(); }

  void trigger_software_device() override {
    if (trigger_ == TriggerSource::software) trigger_after_ns_ = monotonic_now_ns();
  }

  // The still-capture stream in the chosen pixel format (the first offered one by default).
  void configure(int buffer_count) {
    config_ = camera_->generateConfiguration({lc::StreamRole::StillCapture});
    if (!config_ || config_->empty()) throw Error(ErrorKind::unsupported_setting, subject_, "no still-capture stream");
    lc::StreamConfiguration& sc = config_->at(0);
    if (format_) {
      for (const auto& p : kFormats)
        if (p.ours == *format_) sc.pixelFormat = p.theirs;
    } else {
      for (const auto& p : kFormats) {
        const auto offered = sc.formats().pixelformats();
        if (std::find(offered.begin(), offered.end(), p.theirs) != offered.end()) {
          sc.pixelFormat = p.theirs;
          break;
        }
      }
    }
    sc.bufferCount = static_cast<unsigned>(std::max(buffer_count, 2));
    if (config_->validate() == lc::CameraConfiguration::Invalid || !from_lc(sc.pixelFormat)) {
      throw Error(ErrorKind::unsupported_setting, subject_, "no usable still-capture configuration");
    }
    if (camera_->configure(config_.get()) != 0) throw Error(ErrorKind::device_busy, subject_, "cannot configure");
    stream_ = sc.stream();
  }

  // One mapped buffer and one request per buffer of the configured stream.
  void allocate_requests() {
    allocator_ = std::make_unique<lc::FrameBufferAllocator>(camera_);
    if (allocator_->allocate(stream_) < 0) throw Error(ErrorKind::device_busy, subject_, "cannot allocate buffers");
    for (const auto& buffer : allocator_->buffers(stream_)) {
      const auto& plane = buffer->planes().front();  // the formats above are single-plane
      const std::size_t length = plane.offset + plane.length;
      void* p = mmap(nullptr, length, PROT_READ, MAP_SHARED, plane.fd.get(), 0);
      if (p == MAP_FAILED) throw Error(ErrorKind::device_busy, subject_, "cannot map a frame buffer");
      maps_[buffer.get()] = {static_cast<std::uint8_t*>(p), length};
      auto request = camera_->createRequest();
      if (!request || request->addBuffer(stream_, buffer.get()) != 0) {
        throw Error(ErrorKind::device_busy, subject_, "cannot create a request");
      }
      requests_.push_back(std::move(request));
    }
  }

  // Stops the camera if it runs and frees what start_device() set up; safe to call at any time.
  void release_stream() noexcept {
    if (running_) camera_->stop();
    running_ = false;
    camera_->requestCompleted.disconnect(this);
    {
      std::lock_guard lock(mutex_);
      completed_.clear();
    }
    requests_.clear();
    for (const auto& [buffer, map] : maps_) munmap(map.first, map.second);
    maps_.clear();
    if (allocator_ && stream_) allocator_->free(stream_);
    allocator_.reset();
    stream_ = nullptr;
  }

  void on_completed(lc::Request* request) {
    if (request->status() == lc::Request::RequestCancelled) return;
    std::lock_guard lock(mutex_);
    completed_.push_back(request);
    cv_.notify_one();
  }
  void on_disconnected() {
    std::lock_guard lock(mutex_);
    disconnected_ = true;
    cv_.notify_one();
  }

  std::optional<Frame> take(lc::Request* request) {
    lc::FrameBuffer* buffer = request->buffers().at(stream_);
    const lc::FrameMetadata& md = buffer->metadata();
    if (md.status != lc::FrameMetadata::FrameSuccess) {
      ++stats_.frames_incomplete;
      return std::nullopt;
    }
    const auto ts = request->metadata().get(lc::controls::SensorTimestamp).value_or(static_cast<std::int64_t>(md.timestamp));
    if (trigger_ == TriggerSource::software && ts < trigger_after_ns_) return std::nullopt;
    const lc::StreamConfiguration& sc = config_->at(0);
    const auto format = *from_lc(sc.pixelFormat);
    const auto& plane = buffer->planes().front();
    const auto& map = maps_.at(buffer);
    Frame frame;
    try {
      frame.image = convert_buffer(format, map.first + plane.offset, md.planes().front().bytesused,
                                   static_cast<int>(sc.size.width), static_cast<int>(sc.size.height),
                                   format == PixelFormat::mjpeg ? 0 : sc.stride, subject_);
    } catch (const Error& e) {
      if (e.kind() != ErrorKind::incomplete_frame) throw;
      ++stats_.frames_incomplete;
      return std::nullopt;
    }
    ++stats_.image_copies;
    ++stats_.frames_delivered;
    frame.meta.sequence = md.sequence;
    frame.meta.device_timestamp_ns = ts;
    frame.meta.clock_domain = "CLOCK_BOOTTIME";  // libcamera's SensorTimestamp clock
    frame.meta.host_arrival_ns = monotonic_now_ns();
    frame.meta.exposure_us = request->metadata().get(lc::controls::ExposureTime).value_or(static_cast<std::int32_t>(exposure_us_));
    const float gain = request->metadata().get(lc::controls::AnalogueGain).value_or(0.0f);
    frame.meta.gain_db = gain > 0 ? 20.0 * std::log10(gain) : gain_db_;
    frame.meta.trigger = trigger_;
    frame.meta.pixel_format = format;
    return frame;
  }

  std::shared_ptr<lc::Camera> camera_;
  std::string subject_;
  CameraInfo info_;
  lc::ControlList controls_;
  std::optional<PixelFormat> format_;
  TriggerSource trigger_ = TriggerSource::free_run;
  std::int64_t trigger_after_ns_ = 0;
  double exposure_us_ = 0, gain_db_ = 0;
  std::unique_ptr<lc::CameraConfiguration> config_;
  lc::Stream* stream_ = nullptr;
  std::unique_ptr<lc::FrameBufferAllocator> allocator_;
  std::vector<std::unique_ptr<lc::Request>> requests_;
  std::map<const lc::FrameBuffer*, std::pair<std::uint8_t*, std::size_t>> maps_;
  bool running_ = false;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<lc::Request*> completed_;
  bool disconnected_ = false;
  StreamStats stats_;
};

class LibcameraBackend final : public Backend {
 public:
  ~LibcameraBackend() override {
    if (manager_ && started_) manager_->stop();
    if (hung_) (void)manager_.release();  // still inside start() on its thread: leave it be
  }
  std::string scheme() const override { return "libcamera"; }

  std::vector<DeviceListing> enumerate() override {
    std::vector<DeviceListing> out;
    if (!manager()) return out;
    for (const auto& camera : manager_->cameras()) {
      DeviceListing d;
      d.uri = DeviceUri{"libcamera", camera->id(), {}}.to_string();
      d.role = DeviceRole::camera;
      d.description = camera->properties().get(lc::properties::Model).value_or("libcamera camera");
      out.push_back(std::move(d));
    }
    return out;
  }

  std::unique_ptr<Camera> open_camera(const DeviceUri& uri) override {
    if (!manager()) throw Error(ErrorKind::device_not_found, uri.to_string(), "libcamera's camera manager is not available");
    auto camera = manager_->get(uri.id);
    if (!camera) throw Error(ErrorKind::device_not_found, uri.to_string(), "libcamera has no camera with this id");
    return std::make_unique<LibcameraCamera>(std::move(camera), uri);
  }

 private:
  // Starts the one CameraManager of the process, waiting at most kManagerStartLimit.
  lc::CameraManager* manager() {
    if (tried_) return started_ ? manager_.get() : nullptr;
    tried_ = true;
    lc::logSetTarget(lc::LoggingTargetNone);  // its log would break the one-line error policy
    manager_ = std::make_unique<lc::CameraManager>();
    auto result = std::make_shared<std::promise<int>>();
    std::future<int> done = result->get_future();
    std::thread([m = manager_.get(), result] { result->set_value(m->start()); }).detach();
    if (done.wait_for(kManagerStartLimit) != std::future_status::ready) {
      spdlog::debug("libcamera: camera manager did not start within 2 s; listing no cameras");
      hung_ = true;
      return nullptr;
    }
    const int rc = done.get();
    if (rc != 0) {
      spdlog::debug("libcamera: camera manager failed to start ({}); listing no cameras", rc);
      return nullptr;
    }
    started_ = true;
    return manager_.get();
  }

  std::unique_ptr<lc::CameraManager> manager_;
  bool tried_ = false;
  bool started_ = false;
  bool hung_ = false;
};

}  // namespace

std::unique_ptr<Backend> make_libcamera_backend() { return std::make_unique<LibcameraBackend>(); }

}  // namespace facecap::devices
