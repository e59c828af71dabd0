// Projector backends: the X11 display projector under Xvfb (read back with XGetImage), and the
// DLPC350 command encoding byte for byte against the programmer's guide's framing.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "facecap/core/error.h"
#include "facecap/devices/uri.h"
#include "facecap/structured_light/dlpc350.h"
#include "facecap/structured_light/projector_backends.h"
#include "facecap/structured_light/sequence.h"
#include "test_support.h"
#include "xvfb.h"

// Xlib last: its macros (None, Status, ...) would break the headers above.
#include <X11/Xlib.h>
#include <X11/Xutil.h>

namespace sl = facecap::structured_light;
namespace dl = facecap::structured_light::dlpc350;

// Every pixel on the screen is the pattern's grey in R, G and B: full screen, no scaling, no colour
// management.
TEST(X11Projector, ShowsPatternsPixelExactUnderXvfb) {
  if (!facecap::test::Xvfb::installed()) GTEST_SKIP() << "Xvfb not installed";
  facecap::test::Xvfb server(320, 200);
  ASSERT_FALSE(server.display().empty()) << "Xvfb did not start";
  auto projector = sl::open_x11_projector(facecap::devices::parse_device_uri("x11://" + server.display() + "?settle_ms=5"));
  const auto info = projector->info();
  EXPECT_EQ(info.width, 320);
  EXPECT_EQ(info.height, 200);
  EXPECT_EQ(info.settle.count(), 5000);

  sl::SequenceOptions o;
  o.width = 320;
  o.height = 200;
  o.phase_steps = 4;
  o.phase_period = 20;
  const sl::PatternSequence seq = sl::make_sequence(o);
  Display* d = XOpenDisplay(server.display().c_str());
  ASSERT_NE(d, nullptr);
  for (int i : {0, 17, seq.size() - 1}) {  // a coarse Gray plane, a fine row plane, a phase step
    const cv::Mat pattern = seq.render(i);
    projector->show(pattern, i);
    EXPECT_EQ(projector->current_pattern(), i);
    XImage* img = XGetImage(d, DefaultRootWindow(d), 0, 0, 320, 200, AllPlanes, ZPixmap);
    ASSERT_NE(img, nullptr);
    long wrong = 0;
    for (int y = 0; y < 200; ++y)
      for (int x = 0; x < 320; ++x) {
        const unsigned long p = XGetPixel(img, x, y);
        const unsigned g = pattern.at<uchar>(y, x);
        wrong += ((p >> 16) & 0xFF) != g || ((p >> 8) & 0xFF) != g || (p & 0xFF) != g;
      }
    XDestroyImage(img);
    EXPECT_EQ(wrong, 0) << "pattern " << i;
  }
  projector->blank();
  EXPECT_EQ(projector->current_pattern(), -1);
  EXPECT_EQ(facecap::test::thrown_kind([&] { projector->show(cv::Mat(100, 100, CV_8UC1), 0); }),
            facecap::ErrorKind::inconsistent);  // no scaling
  XCloseDisplay(d);
  projector.reset();
  EXPECT_EQ(facecap::test::thrown_kind([] {
              sl::open_x11_projector(facecap::devices::parse_device_uri("x11://:" + std::to_string(999) + "9"));
            }),
            facecap::ErrorKind::device_not_found);
}

// Framing: report ID 0, flags (write + reply = 0x40, read = 0xC0), sequence, length = 2 + payload
// little-endian, CMD3 then CMD2, payload, zero padding to 65 bytes.
TEST(Dlpc350, CommandFramingByteForByte) {
  const auto r = dl::encode(dl::display_mode(true), 7);
  ASSERT_EQ(r.size(), 1u);
  const std::vector<std::uint8_t> expect = {0x00, 0x40, 0x07, 0x03, 0x00, 0x1B, 0x1A, 0x01};
  EXPECT_TRUE(std::equal(expect.begin(), expect.end(), r[0].begin()));
  EXPECT_TRUE(std::all_of(r[0].begin() + 8, r[0].end(), [](std::uint8_t b) { return b == 0; }));

  dl::Command read_status{0x1A, 0x0C, {}, true, false};
  const auto rr = dl::encode(read_status, 1);
  const std::vector<std::uint8_t> expect_read = {0x00, 0xC0, 0x01, 0x02, 0x00, 0x0C, 0x1A};
  EXPECT_TRUE(std::equal(expect_read.begin(), expect_read.end(), rr[0].begin()));

  auto bytes = [](const dl::Command& c) {
    const auto rep = dl::encode(c, 0);
    return std::vector<std::uint8_t>(rep[0].begin() + 5, rep[0].begin() + 7 + static_cast<long>(c.payload.size()));
  };
  // Pattern display mode, data source, trigger mode, start / pause / stop.
  EXPECT_EQ(bytes(dl::pattern_source(dl::PatternSource::flash)), (std::vector<std::uint8_t>{0x22, 0x1A, 0x03}));
  EXPECT_EQ(bytes(dl::pattern_source(dl::PatternSource::video_port)), (std::vector<std::uint8_t>{0x22, 0x1A, 0x00}));
  EXPECT_EQ(bytes(dl::trigger_mode(dl::TriggerMode::internal_or_external)), (std::vector<std::uint8_t>{0x23, 0x1A, 0x01}));
  EXPECT_EQ(bytes(dl::play(dl::PlayState::start)), (std::vector<std::uint8_t>{0x24, 0x1A, 0x02}));
  EXPECT_EQ(bytes(dl::play(dl::PlayState::pause)), (std::vector<std::uint8_t>{0x24, 0x1A, 0x01}));
  EXPECT_EQ(bytes(dl::play(dl::PlayState::stop)), (std::vector<std::uint8_t>{0x24, 0x1A, 0x00}));
  // Exposure 8333 us (0x208D), period 16666 us (0x411A), 32-bit little-endian each.
  EXPECT_EQ(bytes(dl::exposure_and_period(8333, 16666)),
            (std::vector<std::uint8_t>{0x29, 0x1A, 0x8D, 0x20, 0x00, 0x00, 0x1A, 0x41, 0x00, 0x00}));
  // Pattern config: 42 LUT entries, repeat, 42 patterns per trigger out 2, 2 images: each minus one.
  EXPECT_EQ(bytes(dl::pattern_config(42, true, 42, 2)), (std::vector<std::uint8_t>{0x31, 0x1A, 41, 0x01, 41, 0x01}));
  EXPECT_EQ(bytes(dl::trigger_out1(false, 0xBB, 0xBB)), (std::vector<std::uint8_t>{0x1D, 0x1A, 0x00, 0xBB, 0xBB}));
  EXPECT_EQ(bytes(dl::validate_lut()), (std::vector<std::uint8_t>{0x1A, 0x1A, 0x00}));
  EXPECT_EQ(facecap::test::thrown_kind([] { (void)dl::pattern_config(0, false, 1, 1); }), facecap::ErrorKind::usage);
  EXPECT_EQ(facecap::test::thrown_kind([] { (void)dl::exposure_and_period(2000, 1000); }), facecap::ErrorKind::usage);
}

// LUT word: bits 1:0 trigger, 7:2 pattern number, 11:8 bit depth, 14:12 LED, 16 invert, 17 insert
// black, 18 buffer swap, 19 trigger-out previous; sent as three bytes, little-endian, through the
// pattern mailbox (control 2, address 0, data, control 0).
TEST(Dlpc350, PatternLutEncoding) {
  dl::LutEntry e;
  e.trigger = dl::PatternTrigger::external_positive;  // 1
  e.pattern_number = 5;                               // << 2 = 0x14
  e.bit_depth = 1;                                    // 0x100
  e.led = dl::Led::white;                             // 0x7000
  e.insert_black = true;                              // 0x20000
  EXPECT_EQ(e.word(), 0x27115u);
  e.buffer_swap = true;
  e.invert = true;
  EXPECT_EQ(e.word(), 0x77115u);
  dl::LutEntry bad;
  bad.pattern_number = 24;
  EXPECT_EQ(facecap::test::thrown_kind([&] { (void)bad.word(); }), facecap::ErrorKind::usage);

  std::vector<dl::LutEntry> lut(30);  // 90 bytes of data: the message spans two reports
  for (int i = 0; i < 30; ++i) lut[static_cast<std::size_t>(i)].pattern_number = i % 24;
  const auto cmds = dl::load_pattern_lut(lut);
  ASSERT_EQ(cmds.size(), 4u);
  EXPECT_EQ(cmds[0].cmd3, 0x33);
  EXPECT_EQ(cmds[0].payload, (std::vector<std::uint8_t>{2}));
  EXPECT_EQ(cmds[1].cmd3, 0x32);
  EXPECT_EQ(cmds[1].payload, (std::vector<std::uint8_t>{0}));
  EXPECT_EQ(cmds[3].payload, (std::vector<std::uint8_t>{0}));
  const auto reports = dl::encode(cmds[2], 3);
  ASSERT_EQ(reports.size(), 2u);  // 6 header bytes + 90 data = 96 = 64 + 32
  EXPECT_EQ(reports[0][3], 92);   // length: 2 + 90
  EXPECT_EQ(reports[0][4], 0);
  EXPECT_EQ(reports[0][5], 0x34);
  EXPECT_EQ(reports[0][6], 0x1A);
  // Entry 0: internal trigger, pattern 0, depth 1, white, insert black: 0x027100 -> 00 71 02.
  EXPECT_EQ(reports[0][7], 0x00);
  EXPECT_EQ(reports[0][8], 0x71);
  EXPECT_EQ(reports[0][9], 0x02);
  // The second report starts with report ID 0 and continues the data: message byte 64 is data byte 58,
  // the middle byte (58 % 3 == 1) of entry 19 (pattern 19: 0x027100 | 19 << 2 = 0x02714C).
  EXPECT_EQ(reports[1][0], 0x00);
  EXPECT_EQ(reports[1][1], 0x71);
  EXPECT_EQ(reports[1][2], 0x02);
  EXPECT_EQ(reports[1][3], 0x50);  // entry 20, low byte: 20 << 2 = 0x50
}

// A sequence played from flash for hardware-triggered scans: 1-bit frames 24 to an image, 8-bit
// phase frames 3 to an image, a buffer swap at each new image, one trigger-out pulse per pattern.
TEST(Dlpc350, FlashPlanOfAPhaseSequence) {
  facecap::structured_light::SequenceOptions o;
  o.width = 912;
  o.height = 1140;
  o.phase_steps = 4;
  o.phase_period = 16;  // divides 912 (columns only: 1140 is not a multiple of 16)
  const auto seq = facecap::structured_light::make_sequence(o);
  ASSERT_EQ(seq.size(), 2 * 10 + 2 * 11 + 2 + 4);  // 48 frames
  const dl::FlashPlan plan = dl::flash_plan(seq, 5);
  ASSERT_EQ(plan.entries.size(), 48u);
  // 44 one-bit frames fill images 5 (24) and 6 (20); the 4 phase steps take images 7 (3) and 8 (1).
  EXPECT_EQ(plan.images, (std::vector<std::uint8_t>{5, 6, 7, 8}));
  EXPECT_EQ(plan.entries[0].pattern_number, 0);
  EXPECT_FALSE(plan.entries[0].buffer_swap);
  EXPECT_EQ(plan.entries[23].pattern_number, 23);
  EXPECT_EQ(plan.entries[24].pattern_number, 0);
  EXPECT_TRUE(plan.entries[24].buffer_swap);
  EXPECT_EQ(plan.entries[44].bit_depth, 8);
  EXPECT_EQ(plan.entries[44].pattern_number, 0);
  EXPECT_TRUE(plan.entries[44].buffer_swap);
  EXPECT_EQ(plan.entries[46].pattern_number, 2);
  EXPECT_EQ(plan.entries[47].pattern_number, 0);
  EXPECT_TRUE(plan.entries[47].buffer_swap);
  for (const auto& e : plan.entries) EXPECT_FALSE(e.trigger_out_previous);  // a pulse per pattern
  const auto cmds = dl::sequence_commands(plan, 10000, 10500);
  ASSERT_GE(cmds.size(), 4u);
  EXPECT_EQ(cmds.front().cmd3, 0x24);  // stop first
  EXPECT_EQ(cmds.back().cmd3, 0x1A);   // validate last
  EXPECT_EQ(cmds[cmds.size() - 2].payload, (std::vector<std::uint8_t>{47, 0, 0, 3}));  // 48 entries, once, 4 images
}

// The hardware itself: skipped (77) without a LightCrafter 4500 on USB.
TEST(Dlpc350, DeviceAnswersStatusRead) {
  if (dl::Dlpc350Device::list().empty()) GTEST_SKIP() << "no DLPC350 (USB 0451:6401) attached";
  dl::Dlpc350Device device;
  const auto status = device.send(dl::Command{0x1A, 0x0C, {}, true, false});  // main status
  EXPECT_FALSE(status.empty());
}
