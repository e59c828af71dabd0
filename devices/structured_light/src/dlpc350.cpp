// DLPC350 command encoding and its libusb transport (see dlpc350.h).
#include "facecap/structured_light/dlpc350.h"

#include <libusb.h>

#include <algorithm>
#include <cstring>

#include "facecap/core/error.h"

namespace facecap::structured_light::dlpc350 {
namespace {

constexpr std::uint8_t kFlagRead = 0x80;
constexpr std::uint8_t kFlagReply = 0x40;
constexpr std::uint8_t kFlagNack = 0x20;
constexpr std::uint8_t kMailboxClose = 0, kMailboxImages = 1, kMailboxPatterns = 2;
constexpr unsigned kTimeoutMs = 1000;

Command write(std::uint8_t cmd2, std::uint8_t cmd3, std::vector<std::uint8_t> payload) {
  Command c;
  c.cmd2 = cmd2;
  c.cmd3 = cmd3;
  c.payload = std::move(payload);
  return c;
}

void check(bool ok, const std::string& what) {
  if (!ok) throw Error(ErrorKind::usage, "DLPC350 command", what);
}

}  // namespace

std::vector<Report> encode(const Command& command, std::uint8_t seq) {
  // The message: flags, seq, length (2 + payload) LE, CMD3, CMD2, payload.
  std::vector<std::uint8_t> msg;
  const std::size_t length = 2 + command.payload.size();
  check(length <= 0xFFFF, "payload too long");
  msg.push_back(static_cast<std::uint8_t>((command.read ? kFlagRead : 0) | (command.reply || command.read ? kFlagReply : 0)));
  msg.push_back(seq);
  msg.push_back(static_cast<std::uint8_t>(length & 0xFF));
  msg.push_back(static_cast<std::uint8_t>(length >> 8));
  msg.push_back(command.cmd3);
  msg.push_back(command.cmd2);
  msg.insert(msg.end(), command.payload.begin(), command.payload.end());
  std::vector<Report> reports;
  for (std::size_t at = 0; at < msg.size(); at += kReportSize) {
    Report r{};
    r[0] = 0;  // report ID
    const std::size_t n = std::min(kReportSize, msg.size() - at);
    std::memcpy(r.data() + 1, msg.data() + at, n);
    reports.push_back(r);
  }
  return reports;
}

std::uint32_t LutEntry::word() const {
  check(pattern_number >= 0 && pattern_number <= 23, "pattern number must be 0..23");
  check(bit_depth >= 1 && bit_depth <= 8, "bit depth must be 1..8");
  std::uint32_t w = static_cast<std::uint32_t>(trigger) & 0x3;
  w |= static_cast<std::uint32_t>(pattern_number & 0x3F) << 2;
  w |= static_cast<std::uint32_t>(bit_depth & 0xF) << 8;
  w |= static_cast<std::uint32_t>(static_cast<std::uint8_t>(led) & 0x7) << 12;
  if (invert) w |= 1u << 16;
  if (insert_black) w |= 1u << 17;
  if (buffer_swap) w |= 1u << 18;
  if (trigger_out_previous) w |= 1u << 19;
  return w;
}

Command display_mode(bool pattern_mode) { return write(0x1A, 0x1B, {static_cast<std::uint8_t>(pattern_mode ? 1 : 0)}); }
Command pattern_source(PatternSource s) { return write(0x1A, 0x22, {static_cast<std::uint8_t>(s)}); }
Command trigger_mode(TriggerMode m) { return write(0x1A, 0x23, {static_cast<std::uint8_t>(m)}); }
Command play(PlayState s) { return write(0x1A, 0x24, {static_cast<std::uint8_t>(s)}); }

Command exposure_and_period(std::uint32_t exposure_us, std::uint32_t period_us) {
  check(exposure_us > 0 && period_us >= exposure_us, "the frame period must be at least the exposure");
  std::vector<std::uint8_t> p;
  for (std::uint32_t v : {exposure_us, period_us})
    for (int b = 0; b < 4; ++b) p.push_back(static_cast<std::uint8_t>(v >> (8 * b)));
  return write(0x1A, 0x29, std::move(p));
}

Command pattern_config(int lut_entries, bool repeat, int patterns_per_trigger_out2, int images) {
  check(lut_entries >= 1 && lut_entries <= 128, "LUT entries must be 1..128");
  check(patterns_per_trigger_out2 >= 1 && patterns_per_trigger_out2 <= 256, "patterns per trigger out 2 must be 1..256");
  check(images >= 1 && images <= 64, "images must be 1..64");
  return write(0x1A, 0x31,
               {static_cast<std::uint8_t>(lut_entries - 1), static_cast<std::uint8_t>(repeat ? 1 : 0),
                static_cast<std::uint8_t>(patterns_per_trigger_out2 - 1), static_cast<std::uint8_t>((images - 1) & 0x3F)});
}

Command trigger_out1(bool invert, std::uint8_t rising_delay, std::uint8_t falling_delay) {
  return write(0x1A, 0x1D, {static_cast<std::uint8_t>(invert ? 1 : 0), rising_delay, falling_delay});
}

Command validate_lut() { return write(0x1A, 0x1A, {0x00}); }

std::vector<Command> load_pattern_lut(const std::vector<LutEntry>& entries) {
  check(!entries.empty() && entries.size() <= 128, "a pattern LUT holds 1..128 entries");
  std::vector<std::uint8_t> data;
  for (const LutEntry& e : entries) {
    const std::uint32_t w = e.word();
    data.push_back(static_cast<std::uint8_t>(w));
    data.push_back(static_cast<std::uint8_t>(w >> 8));
    data.push_back(static_cast<std::uint8_t>(w >> 16));
  }
  return {write(0x1A, 0x33, {kMailboxPatterns}), write(0x1A, 0x32, {0}), write(0x1A, 0x34, std::move(data)),
          write(0x1A, 0x33, {kMailboxClose})};
}

std::vector<Command> load_image_lut(const std::vector<std::uint8_t>& flash_images) {
  check(!flash_images.empty() && flash_images.size() <= 64, "an image LUT holds 1..64 entries");
  return {write(0x1A, 0x33, {kMailboxImages}), write(0x1A, 0x32, {0}), write(0x1A, 0x34, flash_images),
          write(0x1A, 0x33, {kMailboxClose})};
}

// ---- transport ----

struct Dlpc350Device::Impl {
  libusb_context* ctx = nullptr;
  libusb_device_handle* handle = nullptr;
  std::uint8_t seq = 0;
  std::uint8_t out_ep = 0x01, in_ep = 0x81;
  ~Impl() {
    if (handle) {
      libusb_release_interface(handle, 0);
      libusb_close(handle);
    }
    if (ctx) libusb_exit(ctx);
  }
};

namespace {

std::string serial_of(libusb_device* dev, libusb_device_handle* h) {
  libusb_device_descriptor d{};
  if (libusb_get_device_descriptor(dev, &d) != 0 || d.iSerialNumber == 0) return {};
  unsigned char buf[128] = {};
  const int n = libusb_get_string_descriptor_ascii(h, d.iSerialNumber, buf, sizeof buf);
  return n > 0 ? std::string(reinterpret_cast<char*>(buf), static_cast<std::size_t>(n)) : std::string();
}

template <typename F>
void for_each_dlpc350(libusb_context* ctx, F&& f) {
  libusb_device** list = nullptr;
  const ssize_t n = libusb_get_device_list(ctx, &list);
  for (ssize_t i = 0; i < n; ++i) {
    libusb_device_descriptor d{};
    if (libusb_get_device_descriptor(list[i], &d) != 0) continue;
    if (d.idVendor == kVendorId && d.idProduct == kProductId && f(list[i])) break;
  }
  if (list) libusb_free_device_list(list, 1);
}

}  // namespace

std::vector<std::string> Dlpc350Device::list() {
  std::vector<std::string> out;
  libusb_context* ctx = nullptr;
  if (libusb_init(&ctx) != 0) return out;
  for_each_dlpc350(ctx, [&](libusb_device* dev) {
    libusb_device_handle* h = nullptr;
    if (libusb_open(dev, &h) == 0) {
      out.push_back(serial_of(dev, h));
      libusb_close(h);
    } else {
      out.push_back({});
    }
    return false;
  });
  libusb_exit(ctx);
  return out;
}

Dlpc350Device::Dlpc350Device(const std::string& serial) : impl_(std::make_unique<Impl>()) {
  const std::string subject = "dlpc350://" + serial;
  if (libusb_init(&impl_->ctx) != 0) throw Error(ErrorKind::device_not_found, subject, "libusb cannot start");
  int claim_error = 0;
  for_each_dlpc350(impl_->ctx, [&](libusb_device* dev) {
    libusb_device_handle* h = nullptr;
    if (libusb_open(dev, &h) != 0) return false;
    if (!serial.empty() && serial_of(dev, h) != serial) {
      libusb_close(h);
      return false;
    }
    libusb_set_auto_detach_kernel_driver(h, 1);  // the kernel's usbhid holds it otherwise
    claim_error = libusb_claim_interface(h, 0);
    if (claim_error != 0) {
      libusb_close(h);
      return true;
    }
    impl_->handle = h;
    return true;
  });
  if (claim_error == LIBUSB_ERROR_BUSY)
    throw Error(ErrorKind::device_busy, subject, "the DLPC350's HID interface is claimed by another program");
  if (!impl_->handle) throw Error(ErrorKind::device_not_found, subject, "no DLPC350 (USB 0451:6401) answers");
}

Dlpc350Device::~Dlpc350Device() = default;

std::vector<std::uint8_t> Dlpc350Device::send(const Command& command) {
  const std::string subject = "dlpc350";
  for (Report& r : encode(command, impl_->seq++)) {
    int done = 0;
    // Interrupt OUT carries the 64 bytes after the report ID (libusb talks to the endpoint directly).
    const int rc = libusb_interrupt_transfer(impl_->handle, impl_->out_ep, r.data() + 1, static_cast<int>(kReportSize),
                                             &done, kTimeoutMs);
    if (rc == LIBUSB_ERROR_TIMEOUT) throw Error(ErrorKind::timeout, subject, "no answer to a command");
    if (rc != 0 || done != static_cast<int>(kReportSize))
      throw Error(ErrorKind::disconnected, subject, std::string("USB write failed: ") + libusb_error_name(rc));
  }
  if (!command.read && !command.reply) return {};
  std::array<std::uint8_t, kReportSize> in{};
  int got = 0;
  const int rc = libusb_interrupt_transfer(impl_->handle, impl_->in_ep, in.data(), static_cast<int>(in.size()), &got,
                                           kTimeoutMs);
  if (rc == LIBUSB_ERROR_TIMEOUT) throw Error(ErrorKind::timeout, subject, "no reply");
  if (rc != 0 || got < 4) throw Error(ErrorKind::disconnected, subject, std::string("USB read failed: ") + libusb_error_name(rc));
  if (in[0] & kFlagNack)
    throw Error(ErrorKind::unsupported_setting, subject,
                "the controller refused command 0x" + std::to_string(command.cmd2) + "/" + std::to_string(command.cmd3));
  const std::size_t len = std::min<std::size_t>(in[2] | (in[3] << 8), kReportSize - 4);
  return std::vector<std::uint8_t>(in.begin() + 4, in.begin() + 4 + static_cast<std::ptrdiff_t>(len));
}

// ---- playing a sequence from flash ----

FlashPlan flash_plan(const PatternSequence& sequence, int first_image) {
  if (sequence.size() < 1 || sequence.size() > 128)
    throw Error(ErrorKind::unsupported_setting, "dlpc350", "the pattern LUT holds 1..128 patterns, not " + std::to_string(sequence.size()));
  FlashPlan plan;
  int depth_in_image = 0, used = 0;  // bit depth and slots used of the current image
  for (const PatternFrame& f : sequence.frames()) {
    const bool phase = f.kind == PatternKind::phase_column || f.kind == PatternKind::phase_row;
    const int depth = phase ? 8 : 1;
    const int slots = 24 / depth;
    LutEntry e;
    e.trigger = PatternTrigger::internal;
    e.bit_depth = depth;
    e.led = Led::white;
    e.insert_black = true;
    e.trigger_out_previous = false;
    if (plan.images.empty() || depth != depth_in_image || used == slots) {
      plan.images.push_back(static_cast<std::uint8_t>(first_image + static_cast<int>(plan.images.size())));
      e.buffer_swap = plan.images.size() > 1;
      depth_in_image = depth;
      used = 0;
    }
    e.pattern_number = used++;
    plan.entries.push_back(e);
  }
  if (plan.images.size() > 64 || first_image + static_cast<int>(plan.images.size()) > 256)
    throw Error(ErrorKind::unsupported_setting, "dlpc350", "the sequence needs more than 64 flash images");
  return plan;
}

std::vector<Command> sequence_commands(const FlashPlan& plan, std::uint32_t exposure_us, std::uint32_t period_us) {
  std::vector<Command> c = {play(PlayState::stop), display_mode(true), pattern_source(PatternSource::flash),
                            trigger_mode(TriggerMode::internal_or_external), exposure_and_period(exposure_us, period_us),
                            trigger_out1(false, 0, 0)};
  for (Command& x : load_pattern_lut(plan.entries)) c.push_back(std::move(x));
  for (Command& x : load_image_lut(plan.images)) c.push_back(std::move(x));
  c.push_back(pattern_config(static_cast<int>(plan.entries.size()), false, 1, static_cast<int>(plan.images.size())));
  c.push_back(validate_lut());
  return c;
}

SequenceProjector::SequenceProjector(const std::string& serial, std::uint32_t exposure_us, int first_image)
    : serial_(serial), exposure_us_(exposure_us), first_image_(first_image), device_(serial) {}

void SequenceProjector::load(const PatternSequence& sequence) {
  if (sequence.width() != 912 || sequence.height() != 1140)
    throw Error(ErrorKind::inconsistent, uri(), "plays 912x1140 patterns, not " + std::to_string(sequence.width()) + "x" +
                                                    std::to_string(sequence.height()));
  // The period leaves the DMD a little dark time after each exposure (insert_black).
  for (const Command& c : sequence_commands(flash_plan(sequence, first_image_), exposure_us_, exposure_us_ + 500))
    device_.send(c);
}

void SequenceProjector::play() { device_.send(dlpc350::play(PlayState::start)); }
void SequenceProjector::stop() { device_.send(dlpc350::play(PlayState::stop)); }

}  // namespace facecap::structured_light::dlpc350
