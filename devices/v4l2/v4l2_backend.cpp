// v4l2:// backend (v4l2.h): libv4l2 for the ioctls and mmap, facecap's own conversions.
#include <fcntl.h>
#include <libv4l2.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "facecap/core/error.h"
#include "facecap/devices/pixel_convert.h"
#include "facecap/devices/v4l2.h"

namespace facecap::devices {
namespace fs = std::filesystem;
namespace {

struct FourccPair {
  PixelFormat ours;
  std::uint32_t fourcc;
  const char* name;
};
// In negotiation order: raw grey first (what a measurement camera should give), then the
// uncompressed and compressed colour formats of UVC webcams.
constexpr FourccPair kFourccs[] = {{PixelFormat::mono8, V4L2_PIX_FMT_GREY, "GREY"},
                                   {PixelFormat::yuyv, V4L2_PIX_FMT_YUYV, "YUYV"},
                                   {PixelFormat::mjpeg, V4L2_PIX_FMT_MJPEG, "MJPG"},
                                   {PixelFormat::rgb8, V4L2_PIX_FMT_RGB24, "RGB3"}};

std::optional<FourccPair> by_fourcc(std::uint32_t fourcc) {
  for (const auto& p : kFourccs)
    if (p.fourcc == fourcc) return p;
  return std::nullopt;
}

ErrorKind kind_for_errno(int err) {
  switch (err) {
    case ENOENT:
    case ENXIO: return ErrorKind::device_not_found;
    case EBUSY: return ErrorKind::device_busy;
    case ENODEV:
    case EIO: return ErrorKind::disconnected;
    case EINVAL:
    case ERANGE:
    case ENOTTY: return ErrorKind::unsupported_setting;
    case EACCES:
    case EPERM: return ErrorKind::device_busy;
    default: return ErrorKind::disconnected;
  }
}

int xioctl(int fd, unsigned long request, void* arg) {
  int r;
  do {
    r = v4l2_ioctl(fd, request, arg);
  } while (r == -1 && errno == EINTR);
  return r;
}

// The by-id names that point at each /dev/videoN.
std::map<fs::path, fs::path> by_id_names(const fs::path& by_id_dir) {
  std::map<fs::path, fs::path> out;
  std::error_code ec;
  if (!fs::is_directory(by_id_dir, ec)) return out;
  for (const auto& entry : fs::directory_iterator(by_id_dir, ec)) {
    const fs::path target = fs::weakly_canonical(entry.path(), ec);
    if (!ec) out[target] = entry.path();
  }
  return out;
}

struct Capabilities {
  std::string card, bus;
  std::vector<PixelFormat> formats;
};

std::optional<Capabilities> query(int fd) {
  v4l2_capability cap{};
  if (xioctl(fd, VIDIOC_QUERYCAP, &cap) != 0) return std::nullopt;
  const std::uint32_t caps = (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
  if (!(caps & V4L2_CAP_VIDEO_CAPTURE) || !(caps & V4L2_CAP_STREAMING)) return std::nullopt;  // metadata nodes etc.
  Capabilities out;
  out.card = reinterpret_cast<const char*>(cap.card);
  out.bus = reinterpret_cast<const char*>(cap.bus_info);
  v4l2_fmtdesc desc{};
  desc.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  for (desc.index = 0; xioctl(fd, VIDIOC_ENUM_FMT, &desc) == 0; ++desc.index)
    if (auto p = by_fourcc(desc.pixelformat)) out.formats.push_back(p->ours);
  return out;
}

class V4l2Camera final : public Camera {
 public:
  explicit V4l2Camera(const DeviceUri& uri) : subject_(uri.to_string()) {
    const int raw = ::open(uri.id.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
    if (raw < 0) {
      const int err = errno;
      throw Error(kind_for_errno(err), subject_, std::string("cannot open: ") + std::strerror(err));
    }
    fd_ = v4l2_fd_open(raw, V4L2_DISABLE_CONVERSION);
    if (fd_ < 0) {
      ::close(raw);
      throw Error(ErrorKind::device_not_found, subject_, "libv4l2 does not take this device");
    }
    const auto caps = query(fd_);
    if (!caps) {
      v4l2_close(fd_);
      throw Error(ErrorKind::device_not_found, subject_, "not a V4L2 streaming capture device");
    }
    info_.uri = subject_;
    info_.model = caps->card;
    info_.serial = caps->bus;
    info_.pixel_formats = caps->formats;
    // The buffers are sized for the negotiated format, so it stays as it is while they exist.
    fix_while_streaming(CameraSetting::pixel_format);
    try {
      const std::string fmt = uri.param("format");
      std::optional<PixelFormat> wanted;
      if (!fmt.empty()) {
        for (const auto& p : kFourccs)
          if (fmt == p.name) wanted = p.ours;
        if (!wanted) throw Error(ErrorKind::usage, subject_, "format must be GREY, YUYV, MJPG or RGB3");
      }
      width_ = std::stoi(uri.param("width", "0"));
      height_ = std::stoi(uri.param("height", "0"));
      negotiate(wanted);
    } catch (const std::logic_error&) {
      v4l2_close(fd_);
      throw Error(ErrorKind::usage, subject_, "width and height must be integers");
    } catch (...) {
      v4l2_close(fd_);
      throw;
    }
  }

  ~V4l2Camera() override {
    release_buffers();
    if (fd_ >= 0) v4l2_close(fd_);
  }

  CameraInfo info() const override { return info_; }

  StreamStats stream_stats() const override { return stats_; }

 private:
  void set_exposure_us_device(double exposure_us) override {
    // V4L2 counts absolute exposure in units of 100 us, after switching auto exposure off.
    set_control(V4L2_CID_EXPOSURE_AUTO, V4L2_EXPOSURE_MANUAL, "manual exposure");
    set_control(V4L2_CID_EXPOSURE_ABSOLUTE, static_cast<int>(std::lround(exposure_us / 100.0)), "exposure");
    exposure_us_ = exposure_us;
  }
  void set_gain_db_device(double) override {
    throw Error(ErrorKind::unsupported_setting, subject_, "V4L2 gain has no dB scale; set it with v4l2-ctl");
  }
  void set_pixel_format_device(PixelFormat format) override { negotiate(format); }
  void set_trigger_device(TriggerSource trigger) override {
    if (trigger == TriggerSource::hardware) {
      throw Error(ErrorKind::unsupported_setting, subject_, "V4L2 has no hardware trigger");
    }
    trigger_ = trigger;
  }

  void start_device(int buffer_count) override {
    try {
      map_buffers(static_cast<std::uint32_t>(std::max(buffer_count, 2)));
      v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      if (xioctl(fd_, VIDIOC_STREAMON, &type) != 0) fail("cannot start streaming");
    } catch (...) {
      release_buffers();  // the base stays idle, so nothing of this start may remain
      throw;
    }
    trigger_after_ns_ = 0;
  }

  Frame next_frame_device(std::chrono::milliseconds timeout) override {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) {
        throw Error(ErrorKind::timeout, subject_, "no complete frame within " + std::to_string(timeout.count()) + " ms");
      }
      pollfd pfd{fd_, POLLIN, 0};
      const int r = ::poll(&pfd, 1, static_cast<int>(left.count()));
      if (r < 0 && errno == EINTR) continue;
      if (r < 0 || (pfd.revents & (POLLERR | POLLHUP))) {
        throw Error(ErrorKind::disconnected, subject_, "disconnected: the device went away");
      }
      if (r == 0) continue;
      v4l2_buffer b{};
      b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      b.memory = V4L2_MEMORY_MMAP;
      if (xioctl(fd_, VIDIOC_DQBUF, &b) != 0) {
        if (errno == EAGAIN) continue;
        fail("cannot dequeue a frame");
      }
      std::optional<Frame> frame;
      try {
        frame = take(b);
      } catch (...) {
        xioctl(fd_, VIDIOC_QBUF, &b);
        throw;
      }
      if (xioctl(fd_, VIDIOC_QBUF, &b) != 0) fail("cannot requeue a buffer");
      if (frame) return std::move(*frame);
    }
  }

  void stop_device() noexcept override { release_buffers(); }

  void trigger_software_device() override {
    if (trigger_ == TriggerSource::software) trigger_after_ns_ = monotonic_now_ns();
  }

  // Allocates, maps and queues `count` driver buffers.
  void map_buffers(std::uint32_t count) {
    v4l2_requestbuffers req{};
    req.count = count;
    req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    req.memory = V4L2_MEMORY_MMAP;
    if (xioctl(fd_, VIDIOC_REQBUFS, &req) != 0) fail("cannot allocate buffers");
    for (std::uint32_t i = 0; i < req.count; ++i) {
      v4l2_buffer b{};
      b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      b.memory = V4L2_MEMORY_MMAP;
      b.index = i;
      if (xioctl(fd_, VIDIOC_QUERYBUF, &b) != 0) fail("cannot query buffer");
      void* p = v4l2_mmap(nullptr, b.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, b.m.offset);
      if (p == MAP_FAILED) fail("cannot map buffer");
      maps_.push_back({p, b.length});
      if (xioctl(fd_, VIDIOC_QBUF, &b) != 0) fail("cannot queue buffer");
    }
  }

  // Stops streaming and frees the driver's buffers, if any were allocated.
  void release_buffers() noexcept {
    if (maps_.empty()) return;
    v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    xioctl(fd_, VIDIOC_STREAMOFF, &type);  // a device that is gone cannot refuse
    for (const auto& [p, len] : maps_) v4l2_munmap(p, len);
    maps_.clear();
    v4l2_requestbuffers req{};
    req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    req.memory = V4L2_MEMORY_MMAP;
    xioctl(fd_, VIDIOC_REQBUFS, &req);
  }

  [[noreturn]] void fail(const std::string& what) {
    const int err = errno;
    throw Error(kind_for_errno(err), subject_, what + ": " + std::strerror(err));
  }

  void set_control(std::uint32_t id, int value, const std::string& what) {
    v4l2_control c{id, value};
    if (xioctl(fd_, VIDIOC_S_CTRL, &c) != 0) {
      throw Error(ErrorKind::unsupported_setting, subject_, "cannot set " + what + ": " + std::strerror(errno));
    }
  }

  void negotiate(std::optional<PixelFormat> wanted) {
    std::optional<FourccPair> choice;
    for (const auto& p : kFourccs) {
      const bool offered = std::find(info_.pixel_formats.begin(), info_.pixel_formats.end(), p.ours) != info_.pixel_formats.end();
      if (offered && (!wanted || *wanted == p.ours)) {
        choice = p;
        break;
      }
    }
    if (!choice) {
      throw Error(ErrorKind::unsupported_setting, subject_,
                  wanted ? "the device does not offer " + v4l2_fourcc_name(*wanted)
                         : std::string("the device offers none of GREY, YUYV, MJPG, RGB3"));
    }
    int w = width_, h = height_;
    if (w <= 0 || h <= 0) {  // the largest discrete size in that format
      v4l2_frmsizeenum size{};
      size.pixel_format = choice->fourcc;
      for (size.index = 0; xioctl(fd_, VIDIOC_ENUM_FRAMESIZES, &size) == 0; ++size.index) {
        if (size.type == V4L2_FRMSIZE_TYPE_DISCRETE) {
          if (static_cast<long>(size.discrete.width) * size.discrete.height > static_cast<long>(w) * h) {
            w = static_cast<int>(size.discrete.width);
            h = static_cast<int>(size.discrete.height);
          }
        } else {
          w = static_cast<int>(size.stepwise.max_width);
          h = static_cast<int>(size.stepwise.max_height);
          break;
        }
      }
    }
    v4l2_format f{};
    f.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    f.fmt.pix.pixelformat = choice->fourcc;
    f.fmt.pix.width = static_cast<std::uint32_t>(std::max(w, 1));
    f.fmt.pix.height = static_cast<std::uint32_t>(std::max(h, 1));
    f.fmt.pix.field = V4L2_FIELD_NONE;
    if (xioctl(fd_, VIDIOC_S_FMT, &f) != 0) fail("cannot set format " + std::string(choice->name));
    const auto got = by_fourcc(f.fmt.pix.pixelformat);
    if (!got) throw Error(ErrorKind::unsupported_setting, subject_, "the driver substituted another pixel format");
    format_ = got->ours;
    width_ = static_cast<int>(f.fmt.pix.width);
    height_ = static_cast<int>(f.fmt.pix.height);
    stride_ = f.fmt.pix.bytesperline;
    info_.sensor_width = width_;
    info_.sensor_height = height_;
  }

  std::optional<Frame> take(const v4l2_buffer& b) {
    if (b.flags & V4L2_BUF_FLAG_ERROR) {  // the driver says the data is damaged
      ++stats_.frames_incomplete;
      return std::nullopt;
    }
    const std::int64_t ts = static_cast<std::int64_t>(b.timestamp.tv_sec) * 1'000'000'000 + b.timestamp.tv_usec * 1000;
    if (trigger_ == TriggerSource::software && ts < trigger_after_ns_) return std::nullopt;  // exposed before the trigger
    Frame frame;
    try {
      frame.image = convert_buffer(format_, static_cast<const std::uint8_t*>(maps_[b.index].first), b.bytesused, width_,
                                   height_, format_ == PixelFormat::mjpeg ? 0 : stride_, subject_);
    } catch (const Error& e) {
      if (e.kind() != ErrorKind::incomplete_frame) throw;
      ++stats_.frames_incomplete;
      return std::nullopt;
    }
    ++stats_.image_copies;
    if (last_sequence_ && b.sequence > *last_sequence_ + 1) stats_.frames_missing += b.sequence - *last_sequence_ - 1;
    last_sequence_ = b.sequence;
    frame.meta.sequence = b.sequence;
    frame.meta.device_timestamp_ns = ts;
    frame.meta.clock_domain =
        (b.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC ? "CLOCK_MONOTONIC" : "v4l2";
    frame.meta.host_arrival_ns = monotonic_now_ns();
    frame.meta.exposure_us = exposure_us_;
    frame.meta.trigger = trigger_;
    frame.meta.pixel_format = format_;
    ++stats_.frames_delivered;
    return frame;
  }

  std::string subject_;
  int fd_ = -1;
  CameraInfo info_;
  PixelFormat format_ = PixelFormat::mono8;
  int width_ = 0, height_ = 0;
  std::uint32_t stride_ = 0;
  std::vector<std::pair<void*, std::size_t>> maps_;
  TriggerSource trigger_ = TriggerSource::free_run;
  std::int64_t trigger_after_ns_ = 0;
  double exposure_us_ = 0;
  std::optional<std::uint32_t> last_sequence_;
  StreamStats stats_;
};

class V4l2Backend final : public Backend {
 public:
  std::string scheme() const override { return "v4l2"; }
  std::vector<DeviceListing> enumerate() override { return enumerate_v4l2(); }
  std::unique_ptr<Camera> open_camera(const DeviceUri& uri) override { return std::make_unique<V4l2Camera>(uri); }
};

}  // namespace

std::string v4l2_fourcc_name(PixelFormat format) {
  for (const auto& p : kFourccs)
    if (p.ours == format) return p.name;
  return {};
}

std::vector<DeviceListing> enumerate_v4l2(const fs::path& dev_dir, const fs::path& by_id_dir) {
  std::vector<DeviceListing> out;
  std::error_code ec;
  if (!fs::is_directory(dev_dir, ec)) return out;
  const auto names = by_id_names(by_id_dir);
  std::vector<fs::path> nodes;
  for (const auto& entry : fs::directory_iterator(dev_dir, ec)) {
    if (entry.path().filename().string().rfind("video", 0) == 0) nodes.push_back(entry.path());
  }
  std::sort(nodes.begin(), nodes.end());
  for (const auto& node : nodes) {
    // Non-blocking and short-lived: a busy or broken node is skipped, never waited for.
    const int raw = ::open(node.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
    if (raw < 0) continue;
    const int fd = v4l2_fd_open(raw, V4L2_DISABLE_CONVERSION);
    if (fd < 0) {
      ::close(raw);
      continue;
    }
    const auto caps = query(fd);
    v4l2_close(fd);
    if (!caps) continue;
    const auto it = names.find(fs::weakly_canonical(node, ec));
    DeviceListing listing;
    listing.uri = DeviceUri{"v4l2", (it != names.end() ? it->second : node).string(), {}}.to_string();
    listing.role = DeviceRole::camera;
    std::string formats;
    for (PixelFormat f : caps->formats) formats += (formats.empty() ? "" : ",") + v4l2_fourcc_name(f);
    listing.description = caps->card + " (" + caps->bus + ", " + (formats.empty() ? "no usable format" : formats) + ")";
    out.push_back(std::move(listing));
  }
  return out;
}

std::unique_ptr<Backend> make_v4l2_backend() { return std::make_unique<V4l2Backend>(); }

}  // namespace facecap::devices
