// facecap capture with a colour photo camera over real GigE Vision: the virtual rig's still
// camera served by the fake GigE server on 127.0.0.1 (sim/gige_source.h), which mosaics its colour
// photo as BayerRG8 because the URI asks for it, and facecap's aravis:// backend demosaicing it. The
// session completes unattended with the quick plan at 320x256, `session check` passes, the photos
// are colour, within demosaicing error of the virtual camera's own colour photos, and QA finds the
// face in them.
//
// The range finder is replay:// of a scan the virtual rig's range finder took of the same sitting
// (the same URI and seed, so the same face and pose), not a second GigE camera, so that this test
// needs neither root nor Xvfb: capture_gige_rig_test.cpp puts the range camera on GigE too, on a
// second loopback address in a network namespace, lit by an x11:// projector (docs/devices.md).
// RESOURCE_LOCK gige_loopback: the server binds GVCP port 3956.
#include <gtest/gtest.h>

#include <chrono>
#include <opencv2/imgproc.hpp>
#include <unistd.h>

#include "facecap/core/image_io.h"
#include "facecap/core/rig.h"
#include "facecap/devices/backend.h"
#include "facecap/session/session.h"
#include "facecap/sim/backend.h"
#include "facecap/sim/gige_source.h"
#include "facecap/sim/virtual_rig.h"
#include "facecap/structured_light/acquire.h"
#include "facecap/structured_light/scan_frames.h"
#include "facecap/structured_light/scanner.h"
#include "quick_capture.h"
#include "test_support.h"

namespace facecap {
namespace {
namespace fs = std::filesystem;
using namespace std::chrono_literals;

const char* const kSimUri = "sim://rig?size=320x256";

fs::path rig_file(const fs::path& dir) {
  sim::SimOptions options;
  options.rig.set_camera_size(320, 256);
  const fs::path path = dir / "rig.yaml";
  write_rig_file(sim::VirtualRig(options).rig(), path);
  return path;
}

// The virtual range finder's scan, with the sequence facecap capture asks a hardware projector of
// that size for (the replay projector accepts only the recorded one).
fs::path recorded_scan(const fs::path& dir) {
  auto range = devices::open_range_finder(kSimUri);
  const devices::ProjectorInfo p = range.projector->info();
  const auto sequence = structured_light::ScannerProfile{}.sequence_for(p.width, p.height);
  const auto scan = structured_light::acquire_sequence(*range.camera, *range.projector, sequence);
  write_scan_frames(dir / "scan", scan.sequence, scan.images);
  return dir / "scan";
}

double mean_abs_difference(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  const cv::Scalar m = cv::mean(diff);
  return (m[0] + m[1] + m[2]) / 3;
}

TEST(CaptureGigeColour, ABayerPhotoCameraOverGigeCapturesAColourSessionThatChecks) {
  test::ScratchDir dir("capture_gige_colour");
  sim::register_sim_backend();
  const fs::path scan = recorded_scan(dir.path());
  devices::FakeGigeOptions server;
  server.serial = "FCCAP" + std::to_string(::getpid() % 10000);
  server.frame_rate_hz = 100;  // in software-trigger mode the fake camera looks for a trigger once a period
  sim::GigeServedRig served(kSimUri, sim::ServedCamera::photo, server);

  ASSERT_NO_FATAL_FAILURE(test::capture_quick_plan(rig_file(dir.path()),
                                                   served.camera_uri() + "?trigger=software&pixel_format=bayer_rg8",
                                                   "replay://" + scan.string(), dir / "session"));

  // The photos the server sent are the sim:// camera's colour frames 1, 2, ... (frame 0 it
  // rendered before serving), one per take since every take passed at its first attempt.
  auto direct = devices::open_camera(kSimUri);
  direct->set_pixel_format(devices::PixelFormat::bgr8);
  direct->capture(5000ms);
  const session::Session s = session::read_session(dir / "session");
  for (const char* take : test::kQuickTakes) {
    ASSERT_NE(s.counted(take), nullptr) << take;
    EXPECT_EQ(s.counted(take)->number, 1) << take;
    const cv::Mat photo = read_image(s.photo_path(take));
    ASSERT_EQ(photo.type(), CV_8UC3) << take << ": photo.png is 8-bit colour";
    const cv::Mat reference = direct->capture(5000ms).image;
    ASSERT_EQ(photo.size(), reference.size()) << take;
    // Bilinear demosaicing of this render: 1.25 levels on average (SimOverGige), bounded at 3.
    const double error = mean_abs_difference(photo, reference);
    std::printf("%s: mean |photo - sim colour photo| %.3f levels\n", take, error);
    EXPECT_LE(error, 3.0) << take;
    // Colour indeed: skin is redder than it is blue, by tens of levels on the face's average.
    const cv::Scalar mean = cv::mean(photo);
    EXPECT_GT(mean[2] - mean[0], 10.0) << take;
    // QA runs on the colour photo as on the sim's: the face is found and sharp (capture_cli_test).
    EXPECT_EQ(s.counted(take)->qa.at("face_found"), 1.0) << take;
    EXPECT_GT(s.counted(take)->qa.at("face_sharpness"), 20.0) << take;
  }
}

}  // namespace
}  // namespace facecap
