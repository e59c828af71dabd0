// aravis:// backend: Aravis's interface -> device -> stream split behind the one Camera interface.
//
// Threads: Aravis receives GVSP packets on its own stream thread and fills the buffers of our pool;
// next_frame() pops finished buffers on the caller's thread, converts (the one host copy) and
// pushes the buffer straight back. The "control-lost" signal arrives on Aravis's heartbeat thread
// and only sets an atomic flag.
#include <arv.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <memory>
#include <spdlog/spdlog.h>
#include <thread>

#include "facecap/core/error.h"
#include "facecap/devices/aravis.h"
#include "facecap/devices/paired_range_finder.h"
#include "facecap/devices/pixel_convert.h"
#include "arv_pixel_formats.h"

namespace facecap::devices {
namespace {

using namespace std::chrono_literals;

// GigE Vision bootstrap register "Control Channel Privilege": readable on every GigE device, so
// a failed read means the control channel is gone.
constexpr guint64 kGvbsControlChannelPrivilege = 0x0a00;
// While no frame comes, how often the control channel is checked.
constexpr auto kProbePeriod = 500ms;
// Longest single wait inside next_frame(), so control loss is noticed promptly.
constexpr auto kPopSlice = 50ms;
// How long a register read may go unanswered before the camera counts as gone.
constexpr auto kProbeAnswer = 1000ms;

// A camera whose control channel is gone cannot be closed politely: Aravis would spend seconds
// retrying "stop acquisition" and "leave control" writes nobody answers. Such objects are parked
// here, still referenced, until the process ends, so that reporting "disconnected" stays prompt.
void park_dead(gpointer object) {
  static auto* parked = new std::vector<gpointer>;
  parked->push_back(object);
}

ErrorKind kind_for(const GError* error, ErrorKind fallback) {
  if (error == nullptr || error->domain != ARV_DEVICE_ERROR) return fallback;
  switch (error->code) {
    case ARV_DEVICE_ERROR_NOT_FOUND: return ErrorKind::device_not_found;
    case ARV_DEVICE_ERROR_NOT_CONTROLLER:
    case ARV_DEVICE_ERROR_PROTOCOL_ERROR_BUSY:
    case ARV_DEVICE_ERROR_PROTOCOL_ERROR_ACCESS_DENIED: return ErrorKind::device_busy;
    case ARV_DEVICE_ERROR_TIMEOUT:
    case ARV_DEVICE_ERROR_NOT_CONNECTED:
    case ARV_DEVICE_ERROR_TRANSFER_ERROR: return ErrorKind::disconnected;
    case ARV_DEVICE_ERROR_FEATURE_NOT_FOUND:
    case ARV_DEVICE_ERROR_WRONG_FEATURE:
    case ARV_DEVICE_ERROR_PROTOCOL_ERROR_NOT_IMPLEMENTED:
    case ARV_DEVICE_ERROR_PROTOCOL_ERROR_INVALID_PARAMETER:
    case ARV_DEVICE_ERROR_PROTOCOL_ERROR_INVALID_ADDRESS:
    case ARV_DEVICE_ERROR_PROTOCOL_ERROR_WRITE_PROTECT: return ErrorKind::unsupported_setting;
    default: return fallback;
  }
}

// Throws facecap::Error if `error` is set, and frees it.
void check(GError*& error, const std::string& subject, const std::string& what,
           ErrorKind fallback = ErrorKind::disconnected) {
  if (error == nullptr) return;
  const ErrorKind kind = kind_for(error, fallback);
  const std::string message = what + ": " + error->message;
  g_clear_error(&error);
  throw Error(kind, subject, message);
}

using aravis_formats::from_arv;
using aravis_formats::to_arv;

std::int64_t parse_int_param(const DeviceUri& uri, const std::string& key, std::int64_t fallback) {
  const std::string text = uri.param(key);
  if (text.empty()) return fallback;
  char* end = nullptr;
  const long long value = std::strtoll(text.c_str(), &end, 10);
  if (end == text.c_str() || *end != '\0' || value < 0) {
    throw Error(ErrorKind::usage, uri.to_string(), "'" + key + "' must be a non-negative integer, not '" + text + "'");
  }
  return value;
}

class AravisCamera final : public Camera {
 public:
  AravisCamera(const DeviceUri& uri) : uri_(uri), subject_(uri.to_string()) {
    GError* error = nullptr;
    camera_ = arv_camera_new(uri.id.c_str(), &error);
    if (camera_ == nullptr) {
      const std::string message = error ? error->message : "no such device";
      const ErrorKind kind = kind_for(error, ErrorKind::device_not_found);
      g_clear_error(&error);
      throw Error(kind == ErrorKind::disconnected ? ErrorKind::device_not_found : kind, subject_,
                  "cannot open Aravis device: " + message);
    }
    device_ = arv_camera_get_device(camera_);
    // Aravis asks for GigE Vision control privilege on open; without it every setting would
    // fail (or, with some cameras, go unanswered), so say "busy" now.
    if (ARV_IS_GV_DEVICE(device_) && !arv_gv_device_is_controller(ARV_GV_DEVICE(device_))) {
      g_clear_object(&camera_);
      throw Error(ErrorKind::device_busy, subject_, "the camera is controlled by another application");
    }
    control_lost_handler_ = g_signal_connect(device_, "control-lost", G_CALLBACK(&AravisCamera::on_control_lost), this);
    try {
      configure_from_uri();
      read_info();
      select_pixel_format_from_uri();
    } catch (...) {
      release();
      throw;
    }
  }

  ~AravisCamera() override { release(); }

  CameraInfo info() const override { return info_; }

  StreamStats stream_stats() const override {
    StreamStats s = stats_;
    if (stream_ != nullptr) {
      s.packets_missing = arv_stream_get_info_uint64_by_name(stream_, "n_missing_packets") + closed_.packets_missing;
      s.packets_resent = arv_stream_get_info_uint64_by_name(stream_, "n_resent_packets") + closed_.packets_resent;
      s.resend_requests = arv_stream_get_info_uint64_by_name(stream_, "n_resend_requests") + closed_.resend_requests;
    } else {
      s.packets_missing = closed_.packets_missing;
      s.packets_resent = closed_.packets_resent;
      s.resend_requests = closed_.resend_requests;
    }
    return s;
  }

 private:
  // A setting the camera states bounds for, and the Aravis calls that read and write it.
  struct BoundedSetting {
    const char* feature;  // in "... is not available", "cannot set ..."
    const char* name;     // in "... X is outside [lo, hi]"
    const char* unit;     // after each number of that message
    void (*bounds)(ArvCamera*, double*, double*, GError**);
    void (*set)(ArvCamera*, double, GError**);
    double (*get)(ArvCamera*, GError**);
  };

  // Sets `value` after checking it against the camera's bounds, and returns what the camera
  // took (it may round). Throws facecap::Error (unsupported_setting) naming the bounds.
  double set_bounded(const BoundedSetting& setting, double value) {
    GError* error = nullptr;
    double lo = 0, hi = 0;
    setting.bounds(camera_, &lo, &hi, &error);
    check(error, subject_, std::string(setting.feature) + " is not available", ErrorKind::unsupported_setting);
    if (!(value >= lo && value <= hi)) {
      const std::string unit = setting.unit;
      throw Error(ErrorKind::unsupported_setting, subject_,
                  std::string(setting.name) + " " + std::to_string(value) + unit + " is outside [" + std::to_string(lo) +
                      ", " + std::to_string(hi) + "]" + unit);
    }
    setting.set(camera_, value, &error);
    check(error, subject_, std::string("cannot set ") + setting.feature, ErrorKind::unsupported_setting);
    const double taken = setting.get(camera_, &error);
    g_clear_error(&error);
    return taken;
  }

  void set_exposure_us_device(double exposure_us) override {
    static constexpr BoundedSetting kExposure{"exposure time", "exposure", " us", arv_camera_get_exposure_time_bounds,
                                              arv_camera_set_exposure_time, arv_camera_get_exposure_time};
    exposure_us_ = set_bounded(kExposure, exposure_us);
  }

  void set_gain_db_device(double gain_db) override {
    static constexpr BoundedSetting kGain{"gain", "gain", "", arv_camera_get_gain_bounds, arv_camera_set_gain,
                                          arv_camera_get_gain};
    gain_db_ = set_bounded(kGain, gain_db);
  }

  void set_pixel_format_device(PixelFormat format) override {
    if (std::find(info_.pixel_formats.begin(), info_.pixel_formats.end(), format) == info_.pixel_formats.end()) {
      throw Error(ErrorKind::unsupported_setting, subject_,
                  "the camera does not offer pixel format " + std::string(to_string(format)));
    }
    GError* error = nullptr;
    arv_camera_set_pixel_format(camera_, *to_arv(format), &error);
    check(error, subject_, "cannot set pixel format", ErrorKind::unsupported_setting);
  }

  void set_trigger_device(TriggerSource trigger) override {
    GError* error = nullptr;
    switch (trigger) {
      case TriggerSource::free_run: arv_camera_clear_triggers(camera_, &error); break;
      case TriggerSource::software: arv_camera_set_trigger(camera_, "Software", &error); break;
      case TriggerSource::hardware: arv_camera_set_trigger(camera_, hardware_line().c_str(), &error); break;
    }
    check(error, subject_, "cannot set trigger " + std::string(to_string(trigger)), ErrorKind::unsupported_setting);
    trigger_ = trigger;
  }

  void start_device(int buffer_count) override {
    if (control_lost_) throw Error(ErrorKind::disconnected, subject_, "control of the camera was lost");
    GError* error = nullptr;
    arv_camera_set_acquisition_mode(camera_, ARV_ACQUISITION_MODE_CONTINUOUS, &error);
    check(error, subject_, "cannot set continuous acquisition");
    if (ARV_IS_GV_DEVICE(device_) && !packet_socket_) {
      arv_camera_gv_set_stream_options(camera_, ARV_GV_STREAM_OPTION_PACKET_SOCKET_DISABLED);
    }
    stream_ = arv_camera_create_stream(camera_, nullptr, nullptr, &error);
    if (stream_ == nullptr) check(error, subject_, "cannot open a stream");
    try {
      const guint payload = configure_stream();
      // The buffer pool: Aravis fills these in turn; each is pushed back as soon as it is copied.
      for (int i = 0; i < std::max(buffer_count, 2); ++i) arv_stream_push_buffer(stream_, arv_buffer_new(payload, nullptr));
      last_frame_id_.reset();
      arv_camera_start_acquisition(camera_, &error);
      check(error, subject_, "cannot start acquisition", ErrorKind::device_busy);
    } catch (...) {
      g_clear_object(&stream_);  // the base stays idle, so nothing of this start may remain
      throw;
    }
  }

  Frame next_frame_device(std::chrono::milliseconds timeout) override {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    auto next_probe = std::chrono::steady_clock::now() + kProbePeriod;
    for (;;) {
      if (control_lost_) throw Error(ErrorKind::disconnected, subject_, "disconnected: control of the camera was lost");
      const auto now = std::chrono::steady_clock::now();
      if (now >= deadline) {
        throw Error(ErrorKind::timeout, subject_,
                    "no complete frame within " + std::to_string(timeout.count()) + " ms" +
                        (stats_.frames_incomplete > 0
                             ? " (" + std::to_string(stats_.frames_incomplete) + " incomplete frames dropped)"
                             : ""));
      }
      const auto slice = std::min<std::chrono::steady_clock::duration>(deadline - now, kPopSlice);
      const auto slice_us = std::chrono::duration_cast<std::chrono::microseconds>(slice).count();
      ArvBuffer* buffer = arv_stream_timeout_pop_buffer(stream_, static_cast<guint64>(std::max<long>(slice_us, 1)));
      if (buffer == nullptr) {
        check_control_channel(next_probe);
        continue;
      }
      std::optional<Frame> frame;
      try {
        frame = take(buffer);
      } catch (...) {
        arv_stream_push_buffer(stream_, buffer);
        throw;
      }
      arv_stream_push_buffer(stream_, buffer);
      if (frame) return std::move(*frame);
    }
  }

  void stop_device() noexcept override { close_stream(); }

  void trigger_software_device() override {
    if (trigger_ != TriggerSource::software) return;
    GError* error = nullptr;
    arv_camera_software_trigger(camera_, &error);
    check(error, subject_, "software trigger failed");
  }

  static void on_control_lost(ArvDevice*, gpointer self) {
    static_cast<AravisCamera*>(self)->control_lost_ = true;
  }

  // Ends acquisition and releases the stream, if one is open.
  void close_stream() noexcept {
    if (stream_ == nullptr) return;
    update_transport_stats();
    if (control_lost_) {
      park_dead(stream_);
      stream_ = nullptr;
      return;
    }
    GError* error = nullptr;
    arv_camera_stop_acquisition(camera_, &error);
    g_clear_error(&error);  // stopping must release the stream whatever the camera says
    g_clear_object(&stream_);
  }

  // The stream's transport settings (resend, timeouts, receive buffer); returns the payload size.
  guint configure_stream() {
    if (ARV_IS_GV_STREAM(stream_)) {
      g_object_set(stream_, "packet-resend",
                   resend_ ? ARV_GV_STREAM_PACKET_RESEND_ALWAYS : ARV_GV_STREAM_PACKET_RESEND_NEVER, nullptr);
      if (packet_timeout_us_ > 0) g_object_set(stream_, "packet-timeout", static_cast<guint>(packet_timeout_us_), nullptr);
      if (frame_retention_us_ > 0)
        g_object_set(stream_, "frame-retention", static_cast<guint>(frame_retention_us_), nullptr);
    }
    GError* error = nullptr;
    const guint payload = arv_camera_get_payload(camera_, &error);
    check(error, subject_, "cannot read the payload size");
    if (ARV_IS_GV_STREAM(stream_)) {
      // A camera sends a frame's packets in one burst; the kernel's default UDP receive buffer
      // (about 200 KB) overflows on one 512x512 frame when the receiving thread is not scheduled
      // at once. Ask for several frames' worth (the kernel caps it at net.core.rmem_max).
      const auto wanted = socket_buffer_bytes_ > 0 ? socket_buffer_bytes_
                                                   : std::max<std::int64_t>(4 * std::int64_t{payload}, 1 << 20);
      g_object_set(stream_, "socket-buffer", ARV_GV_STREAM_SOCKET_BUFFER_FIXED, "socket-buffer-size",
                   static_cast<gint>(std::min<std::int64_t>(wanted, 1 << 30)), nullptr);
    }
    return payload;
  }

  void release() {
    close_stream();
    if (device_ != nullptr && control_lost_handler_ != 0) g_signal_handler_disconnect(device_, control_lost_handler_);
    control_lost_handler_ = 0;
    device_ = nullptr;
    if (control_lost_ && camera_ != nullptr) {
      park_dead(camera_);
      camera_ = nullptr;
    }
    g_clear_object(&camera_);
  }

  // Transport counters live in the stream object; keep them when a stream is closed.
  void update_transport_stats() {
    if (stream_ == nullptr) return;
    closed_.packets_missing += arv_stream_get_info_uint64_by_name(stream_, "n_missing_packets");
    closed_.packets_resent += arv_stream_get_info_uint64_by_name(stream_, "n_resent_packets");
    closed_.resend_requests += arv_stream_get_info_uint64_by_name(stream_, "n_resend_requests");
  }

  // The control-channel check runs on its own thread: Aravis retries an unanswered GVCP read for
  // seconds, but a camera that is there answers within milliseconds, so next_frame() waits for
  // the answer at most kProbeAnswer and calls the camera disconnected after that.
  struct ProbeState {
    std::atomic<bool> done{false};
    std::atomic<bool> ok{false};
    std::chrono::steady_clock::time_point started;
  };

  void start_probe() {
    auto state = std::make_shared<ProbeState>();
    state->started = std::chrono::steady_clock::now();
    auto* device = static_cast<ArvDevice*>(g_object_ref(device_));  // the thread holds its own reference
    std::thread([state, device] {
      GError* error = nullptr;
      guint32 value = 0;
      state->ok = arv_device_read_register(device, kGvbsControlChannelPrivilege, &value, &error);
      g_clear_error(&error);
      state->done = true;
      g_object_unref(device);
    }).detach();
    probe_ = state;
  }

  // Throws disconnected when the running probe failed or is overdue; starts one when due.
  void check_control_channel(std::chrono::steady_clock::time_point& next_probe) {
    if (!arv_camera_is_gv_device(camera_)) return;  // USB3 Vision reports loss through control-lost
    const auto now = std::chrono::steady_clock::now();
    if (probe_) {
      if (probe_->done) {
        const bool ok = probe_->ok;
        probe_.reset();
        if (!ok) declare_disconnected("the camera does not answer register reads");
      } else if (now - probe_->started > kProbeAnswer) {
        declare_disconnected("the camera has not answered a register read for " +
                             std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(now - probe_->started).count()) +
                             " ms");
      }
      return;
    }
    if (now >= next_probe) {
      start_probe();
      next_probe = now + kProbePeriod;
    }
  }

  [[noreturn]] void declare_disconnected(const std::string& why) {
    control_lost_ = true;
    throw Error(ErrorKind::disconnected, subject_, "disconnected: " + why);
  }

  // One popped buffer: a good frame, or nothing (counted) when it is damaged.
  std::optional<Frame> take(ArvBuffer* buffer) {
    const ArvBufferStatus status = arv_buffer_get_status(buffer);
    if (status != ARV_BUFFER_STATUS_SUCCESS) {
      ++stats_.frames_incomplete;
      spdlog::debug("{}: dropped frame {} (Aravis buffer status {})", subject_, arv_buffer_get_frame_id(buffer),
                    static_cast<int>(status));
      return std::nullopt;
    }
    const ArvBufferPayloadType payload = arv_buffer_get_payload_type(buffer);
    if (payload != ARV_BUFFER_PAYLOAD_TYPE_IMAGE && payload != ARV_BUFFER_PAYLOAD_TYPE_EXTENDED_CHUNK_DATA) {
      ++stats_.frames_incomplete;
      return std::nullopt;
    }
    const ArvPixelFormat arv_format = arv_buffer_get_image_pixel_format(buffer);
    const auto format = from_arv(arv_format);
    if (!format) {
      throw Error(ErrorKind::unsupported_setting, subject_,
                  "the camera sends pixel format " + std::to_string(static_cast<unsigned>(arv_format)) +
                      ", which facecap does not decode");
    }
    size_t size = 0;
    const auto* data = static_cast<const std::uint8_t*>(arv_buffer_get_image_data(buffer, &size));
    const int width = arv_buffer_get_image_width(buffer);
    const int height = arv_buffer_get_image_height(buffer);
    gint x_padding = 0, y_padding = 0;
    arv_buffer_get_image_padding(buffer, &x_padding, &y_padding);
    const std::size_t stride = packed_row_bytes(*format, width) + static_cast<std::size_t>(std::max(x_padding, 0));

    Frame frame;
    frame.image = convert_buffer(*format, data, size, width, height, stride, subject_);
    ++stats_.image_copies;

    // GigE Vision 1.x block ids are 16 bit and wrap from 65535 to 1 (0 is reserved); unwrap them
    // so that sequence numbers keep rising. The device's own id is (sequence - 1) % 65535 + 1.
    const guint64 raw_id = arv_buffer_get_frame_id(buffer);
    if (last_raw_id_ && raw_id < *last_raw_id_ && *last_raw_id_ - raw_id > 32768 && *last_raw_id_ <= 65535) {
      wrap_offset_ += 65535;
    }
    last_raw_id_ = raw_id;
    const guint64 frame_id = raw_id + wrap_offset_;
    if (last_frame_id_ && frame_id > *last_frame_id_ + 1) stats_.frames_missing += frame_id - *last_frame_id_ - 1;
    last_frame_id_ = frame_id;

    frame.meta.sequence = frame_id;
    frame.meta.device_timestamp_ns = static_cast<std::int64_t>(arv_buffer_get_timestamp(buffer));
    frame.meta.clock_domain = "aravis:" + uri_.id;
    // Aravis stamps arrival on the real-time clock; move it onto CLOCK_MONOTONIC.
    const std::int64_t mono_now = monotonic_now_ns();
    const std::int64_t real_now = g_get_real_time() * 1000;
    const auto system_ts = static_cast<std::int64_t>(arv_buffer_get_system_timestamp(buffer));
    frame.meta.host_arrival_ns = system_ts > 0 ? mono_now - (real_now - system_ts) : mono_now;
    frame.meta.exposure_us = exposure_us_;
    frame.meta.gain_db = gain_db_;
    frame.meta.trigger = trigger_;
    frame.meta.pixel_format = *format;
    ++stats_.frames_delivered;
    return frame;
  }

  std::string hardware_line() {
    if (!trigger_line_.empty()) return trigger_line_;
    GError* error = nullptr;
    guint n = 0;
    const char** sources = arv_camera_dup_available_trigger_sources(camera_, &n, &error);
    check(error, subject_, "cannot list trigger sources", ErrorKind::unsupported_setting);
    std::string line;
    for (guint i = 0; i < n && line.empty(); ++i)
      if (std::string_view(sources[i]) != "Software") line = sources[i];
    g_free(sources);
    if (line.empty()) throw Error(ErrorKind::unsupported_setting, subject_, "the camera has no hardware trigger input");
    return line;
  }

  void configure_from_uri() {
    const std::string resend = uri_.param("resend", "on");
    if (resend != "on" && resend != "off") throw Error(ErrorKind::usage, subject_, "resend must be on or off");
    resend_ = resend == "on";
    packet_timeout_us_ = parse_int_param(uri_, "packet_timeout_us", 0);
    frame_retention_us_ = parse_int_param(uri_, "frame_retention_us", 0);
    socket_buffer_bytes_ = parse_int_param(uri_, "socket_buffer", 0);
    trigger_line_ = uri_.param("trigger_line");
    // Aravis's packet-socket receiver (PF_PACKET) is the fast path on a real NIC but sees nothing
    // on loopback, where the fake camera and a local server live: use the plain UDP socket there.
    const std::string socket = uri_.param("packet_socket", "auto");
    if (socket != "auto" && socket != "off") throw Error(ErrorKind::usage, subject_, "packet_socket must be auto or off");
    packet_socket_ = socket == "auto" && !on_loopback();
    GError* error = nullptr;
    if (const auto packet_size = parse_int_param(uri_, "packet_size", 0); packet_size > 0) {
      if (!ARV_IS_GV_DEVICE(device_)) throw Error(ErrorKind::unsupported_setting, subject_, "packet_size is for GigE cameras");
      arv_gv_device_set_packet_size(ARV_GV_DEVICE(device_), static_cast<gint>(packet_size), &error);
      check(error, subject_, "cannot set packet size", ErrorKind::unsupported_setting);
    }
    const auto width = parse_int_param(uri_, "width", 0);
    const auto height = parse_int_param(uri_, "height", 0);
    if (width > 0 || height > 0) {
      gint x = 0, y = 0, w = 0, h = 0;
      arv_camera_get_region(camera_, &x, &y, &w, &h, &error);
      check(error, subject_, "cannot read the region of interest", ErrorKind::unsupported_setting);
      arv_camera_set_region(camera_, 0, 0, width > 0 ? static_cast<gint>(width) : w,
                            height > 0 ? static_cast<gint>(height) : h, &error);
      check(error, subject_, "cannot set the region of interest", ErrorKind::unsupported_setting);
    }
    if (const std::string rate = uri_.param("frame_rate"); !rate.empty()) {
      char* end = nullptr;
      const double hz = std::strtod(rate.c_str(), &end);
      if (end == rate.c_str() || *end != '\0' || !(hz > 0)) throw Error(ErrorKind::usage, subject_, "bad frame_rate");
      arv_camera_set_frame_rate(camera_, hz, &error);
      check(error, subject_, "cannot set frame rate", ErrorKind::unsupported_setting);
    }
    const std::string trigger = uri_.param("trigger", "free_run");
    if (trigger == "free_run") set_trigger(TriggerSource::free_run);
    else if (trigger == "software") set_trigger(TriggerSource::software);
    else if (trigger == "hardware") set_trigger(TriggerSource::hardware);
    else throw Error(ErrorKind::usage, subject_, "trigger must be free_run, software or hardware");
  }

  // pixel_format=NAME (frame.h's names: mono8, rgb8, bayer_rg8, ...): a colour camera's photo
  // format is chosen in the URI; it needs the formats the camera offers, hence after read_info().
  void select_pixel_format_from_uri() {
    const std::string name = uri_.param("pixel_format");
    if (name.empty()) return;
    PixelFormat format{};
    try {
      format = pixel_format_from_string(name);
    } catch (const Error&) {
      throw Error(ErrorKind::usage, subject_, "pixel_format '" + name + "' is not a pixel format (docs/devices.md)");
    }
    set_pixel_format_device(format);
  }

  bool on_loopback() const {
    if (!ARV_IS_GV_DEVICE(device_)) return false;
    GSocketAddress* address = arv_gv_device_get_device_address(ARV_GV_DEVICE(device_));
    bool loopback = false;
    if (address != nullptr && G_IS_INET_SOCKET_ADDRESS(address)) {
      loopback = g_inet_address_get_is_loopback(g_inet_socket_address_get_address(G_INET_SOCKET_ADDRESS(address)));
    }
    return loopback;
  }

  void read_info() {
    GError* error = nullptr;
    info_.uri = subject_;
    auto text = [&](const char* value) {
      std::string out = value ? value : "";
      g_clear_error(&error);
      return out;
    };
    info_.vendor = text(arv_camera_get_vendor_name(camera_, &error));
    info_.model = text(arv_camera_get_model_name(camera_, &error));
    info_.serial = text(arv_camera_get_device_serial_number(camera_, &error));
    gint w = 0, h = 0;
    arv_camera_get_sensor_size(camera_, &w, &h, &error);
    g_clear_error(&error);
    info_.sensor_width = w;
    info_.sensor_height = h;
    guint n = 0;
    gint64* formats = arv_camera_dup_available_pixel_formats(camera_, &n, &error);
    g_clear_error(&error);
    for (guint i = 0; i < n; ++i)
      if (auto f = from_arv(static_cast<ArvPixelFormat>(formats[i]))) info_.pixel_formats.push_back(*f);
    g_free(formats);
    exposure_us_ = arv_camera_get_exposure_time(camera_, &error);
    g_clear_error(&error);
    gain_db_ = arv_camera_get_gain(camera_, &error);
    g_clear_error(&error);
  }

  DeviceUri uri_;
  std::string subject_;
  ArvCamera* camera_ = nullptr;
  ArvDevice* device_ = nullptr;  // owned by camera_
  ArvStream* stream_ = nullptr;
  gulong control_lost_handler_ = 0;
  std::atomic<bool> control_lost_{false};
  std::shared_ptr<ProbeState> probe_;
  CameraInfo info_;
  bool resend_ = true;
  bool packet_socket_ = true;
  std::int64_t packet_timeout_us_ = 0;
  std::int64_t frame_retention_us_ = 0;
  std::int64_t socket_buffer_bytes_ = 0;
  std::string trigger_line_;
  double exposure_us_ = 0;
  double gain_db_ = 0;
  TriggerSource trigger_ = TriggerSource::free_run;
  std::optional<guint64> last_frame_id_;
  std::optional<guint64> last_raw_id_;
  guint64 wrap_offset_ = 0;
  StreamStats stats_;
  StreamStats closed_;
};

class AravisBackend final : public Backend {
 public:
  explicit AravisBackend(const AravisBackendOptions& options) {
    if (options.enable_fake_interface) arv_enable_interface("Fake");
  }
  std::string scheme() const override { return "aravis"; }

  std::vector<DeviceListing> enumerate() override {
    // Discovery broadcasts on every interface and waits briefly for answers; nothing found is
    // an empty list, never an error.
    arv_update_device_list();
    std::vector<DeviceListing> out;
    const unsigned n = arv_get_n_devices();
    for (unsigned i = 0; i < n; ++i) {
      auto str = [](const char* s) { return std::string(s ? s : ""); };
      DeviceUri uri{"aravis", str(arv_get_device_id(i)), {}};
      DeviceListing listing;
      listing.uri = uri.to_string();
      listing.role = DeviceRole::camera;
      listing.description = str(arv_get_device_vendor(i)) + " " + str(arv_get_device_model(i)) + " (" +
                            str(arv_get_device_protocol(i)) + ", serial " + str(arv_get_device_serial_nbr(i)) + ")";
      out.push_back(std::move(listing));
    }
    return out;
  }

  std::unique_ptr<Camera> open_camera(const DeviceUri& uri) override { return std::make_unique<AravisCamera>(uri); }

  // aravis://ID?projector=URI: this camera beside a projector of any backend (paired_range_finder.h).
  RangeFinderDevices open_range_finder(const DeviceUri& uri) override {
    const std::string projector_uri = uri.param("projector");
    if (projector_uri.empty()) {
      throw Error(ErrorKind::unsupported_setting, uri.to_string(),
                  "an Aravis camera is a range finder only beside a projector: aravis://ID?projector=URI");
    }
    DeviceUri camera_uri = uri;
    camera_uri.params.erase("projector");
    auto camera = std::make_unique<AravisCamera>(camera_uri);
    return pair_range_finder(std::move(camera), devices::open_projector(projector_uri));
  }
};

}  // namespace

std::unique_ptr<Backend> make_aravis_backend(const AravisBackendOptions& options) {
  return std::make_unique<AravisBackend>(options);
}

}  // namespace facecap::devices
