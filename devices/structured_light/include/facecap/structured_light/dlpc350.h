#pragma once
// TI DLPC350 (DLP LightCrafter 4500) pattern-sequence control over USB HID, after TI's "DLPC350
// Programmer's Guide" (DLPU010): the USB command set that puts the controller into pattern mode,
// loads the pattern LUT, sets exposure, trigger and trigger outputs, and plays or stops the sequence.
//
// Framing (USB HID, 64-byte reports, each written with report ID 0 in front, so 65 bytes):
//   byte 0      report ID 0
//   byte 1      flags: bit 7 read (1) / write (0), bit 6 reply wanted, bit 5 nack (device to host),
//               bits 2..0 destination (0 = projector control)
//   byte 2      sequence number
//   bytes 3..4  length of what follows the length field (2 command bytes + payload), little-endian
//   byte 5      CMD3, byte 6 CMD2 (the 16-bit command CMD2:CMD3, little-endian)
//   bytes 7..   payload; the message continues in further reports (again with report ID 0) when it
//               is longer than one report; the last report is zero-padded.
//
// The encoding is pure (encode(), the command builders) and tested byte for byte; Dlpc350Device sends
// it through libusb. Threads: a Dlpc350Device is used from one thread at a time.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "facecap/structured_light/acquire.h"

namespace facecap::structured_light::dlpc350 {

inline constexpr std::uint16_t kVendorId = 0x0451;   // Texas Instruments
inline constexpr std::uint16_t kProductId = 0x6401;  // DLPC350 (LightCrafter 4500)
inline constexpr std::size_t kReportSize = 64;

using Report = std::array<std::uint8_t, kReportSize + 1>;  // report ID 0, then 64 bytes

struct Command {
  std::uint8_t cmd2 = 0, cmd3 = 0;
  std::vector<std::uint8_t> payload;
  bool read = false;   // a read request (the payload then holds the read's parameters, usually none)
  bool reply = true;   // ask the controller to acknowledge a write
};

// The HID reports that carry `command` with sequence number `seq`.
std::vector<Report> encode(const Command& command, std::uint8_t seq);

enum class PatternSource : std::uint8_t { video_port = 0, flash = 3 };
enum class TriggerMode : std::uint8_t { vsync = 0, internal_or_external = 1, external_exposure = 2 };
enum class PatternTrigger : std::uint8_t { internal = 0, external_positive = 1, external_negative = 2, none = 3 };
enum class Led : std::uint8_t { none = 0, red = 1, green = 2, yellow = 3, blue = 4, magenta = 5, cyan = 6, white = 7 };
enum class PlayState : std::uint8_t { stop = 0, pause = 1, start = 2 };

// One entry of the pattern LUT: which bit plane(s) of which image buffer to show, how it is triggered.
struct LutEntry {
  PatternTrigger trigger = PatternTrigger::internal;
  int pattern_number = 0;  // bit plane 0..23 (bit depth 1) or the group index for deeper patterns
  int bit_depth = 1;       // 1..8
  Led led = Led::white;
  bool invert = false;
  bool insert_black = true;        // black after the pattern (lets the DMD settle between patterns)
  bool buffer_swap = false;        // switch to the next image buffer before this pattern
  bool trigger_out_previous = false;  // share the previous pattern's trigger-out pulse
  // The 24-bit LUT word. Throws facecap::Error (usage) for a field out of range.
  std::uint32_t word() const;
};

Command display_mode(bool pattern_mode);                       // 0x1A 0x1B
Command pattern_source(PatternSource source);                  // 0x1A 0x22
Command trigger_mode(TriggerMode mode);                        // 0x1A 0x23
Command play(PlayState state);                                 // 0x1A 0x24
Command exposure_and_period(std::uint32_t exposure_us, std::uint32_t period_us);  // 0x1A 0x29
// entries 1..128, patterns_per_trigger_out2 1..256, images 1..64
Command pattern_config(int lut_entries, bool repeat, int patterns_per_trigger_out2, int images);  // 0x1A 0x31
Command trigger_out1(bool invert, std::uint8_t rising_delay, std::uint8_t falling_delay);  // 0x1A 0x1D
Command validate_lut();                                        // 0x1A 0x1A
// Loading the pattern LUT: open the mailbox for pattern definitions, address 0, the entries (3 bytes
// each, little-endian), close the mailbox.
std::vector<Command> load_pattern_lut(const std::vector<LutEntry>& entries);  // 0x1A 0x33, 0x32, 0x34
// Loading the image LUT (which flash image each buffer swap brings): mailbox for image indexes.
std::vector<Command> load_image_lut(const std::vector<std::uint8_t>& flash_images);

// A DLPC350 on USB. Opening claims its HID interface; commands go out as interrupt transfers.
class Dlpc350Device {
 public:
  // Serial numbers of attached DLPC350s (empty without hardware; never throws for absence).
  static std::vector<std::string> list();
  // Throws facecap::Error: device_not_found (none, or not that serial), device_busy (claimed).
  explicit Dlpc350Device(const std::string& serial = {});
  ~Dlpc350Device();
  Dlpc350Device(const Dlpc350Device&) = delete;
  Dlpc350Device& operator=(const Dlpc350Device&) = delete;

  // Sends a command; for reads and acknowledged writes, returns the reply's payload. Throws
  // facecap::Error: timeout, disconnected, unsupported_setting (the controller nacked).
  std::vector<std::uint8_t> send(const Command& command);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// How a pattern sequence plays from the controller's flash: the flash holds the sequence's frames
// in order, 1-bit frames (Gray planes, white, black) packed 24 to a 24-bit image as bit planes
// 0..23, 8-bit frames (phase steps) three to an image as groups 0..2, a fresh image wherever the bit
// depth changes; the images start at flash index `first_image`. Every LUT entry pulses TRIG_OUT_1
// on its own (no shared pulses), so the camera gets one trigger per pattern. Throws
// facecap::Error (unsupported_setting) for a sequence the LUT cannot hold (over 128 frames or 64 images).
struct FlashPlan {
  std::vector<LutEntry> entries;      // one per frame of the sequence
  std::vector<std::uint8_t> images;   // flash image index of each image buffer, in play order
};
FlashPlan flash_plan(const PatternSequence& sequence, int first_image = 0);

// The commands that make the controller play `plan` once, internally timed (`exposure_us` per
// pattern, `period_us` between pattern starts), with TRIG_OUT_1 high at each pattern's start.
std::vector<Command> sequence_commands(const FlashPlan& plan, std::uint32_t exposure_us, std::uint32_t period_us);

// A DLPC350 as the TriggeringProjector of hardware-synchronised scans (acquire.h): load() checks the
// plan and sends sequence_commands, play() starts, stop() stops. The DMD is 912x1140.
class SequenceProjector final : public TriggeringProjector {
 public:
  // Throws as Dlpc350Device's constructor.
  explicit SequenceProjector(const std::string& serial = {}, std::uint32_t exposure_us = 16667, int first_image = 0);
  std::string uri() const override { return "dlpc350://" + serial_; }
  cv::Size size() const override { return {912, 1140}; }
  void load(const PatternSequence& sequence) override;
  void play() override;
  void stop() override;

 private:
  std::string serial_;
  std::uint32_t exposure_us_;
  int first_image_;
  Dlpc350Device device_;
};

}  // namespace facecap::structured_light::dlpc350
