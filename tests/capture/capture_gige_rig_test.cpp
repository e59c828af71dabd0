// facecap capture with both devices GigE Vision cameras over the real protocol, as a lab wires
// them (docs/devices.md, "Two GigE Vision cameras and a projector"): the virtual rig's still
// camera served on 127.0.0.1 as a BayerRG8 colour camera, its range camera served on 127.0.0.2,
// and the projector an x11:// display (Xvfb) that the `facecap capture` process draws the
// patterns on. The served range camera sees what that display shows: before each frame it
// renders, the server reads the display back and lights the virtual scene with it
// (GigeServedRig::light_from), the light path a real projector and camera share through the air.
//
// Two cameras need two addresses (each fake camera holds GVCP port 3956 on its address), so the
// test moves itself into a network namespace of its own (unshare, root only: skipped elsewhere)
// with 127.0.0.2 added to its loopback; the servers, Xvfb and facecap all run in it, and nothing
// changes on the host's network.
//
// Checked: the quick plan completes unattended, `session check` passes, every photo is colour, and
// every take's stored scan decodes, with the true rig, to the virtual face's true depth.
// RESOURCE_LOCK gige_loopback, as the other GigE tests (not needed inside the namespace, but the
// tests are slow and share two cores).
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <net/if.h>
#include <sched.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <opencv2/core.hpp>

#include "facecap/core/image_io.h"
#include "facecap/core/rig.h"
#include "facecap/devices/backend.h"
#include "facecap/session/session.h"
#include "facecap/sim/backend.h"
#include "facecap/sim/gige_source.h"
#include "facecap/sim/subject.h"
#include "facecap/sim/virtual_rig.h"
#include "facecap/structured_light/acquire.h"
#include "facecap/structured_light/decode.h"
#include "facecap/structured_light/scan_frames.h"
#include "facecap/structured_light/scanner.h"
#include "facecap/structured_light/triangulate.h"
#include "quick_capture.h"
#include "test_support.h"
#include "xvfb.h"

// Xlib last: its macros (None, Status, ...) would break the headers above.
#include <X11/Xlib.h>
#include <X11/Xutil.h>

namespace facecap {
namespace {
namespace fs = std::filesystem;
namespace sl = structured_light;

const char* const kSimUri = "sim://rig?size=320x256";

// Sets `name`'s flags or address through the classic interface ioctls; false on failure.
bool set_interface(int fd, const char* name, unsigned long request, const char* address) {
  ifreq r{};
  std::strncpy(r.ifr_name, name, IFNAMSIZ - 1);
  if (address == nullptr) {
    if (ioctl(fd, SIOCGIFFLAGS, &r) != 0) return false;
    r.ifr_flags |= IFF_UP | IFF_RUNNING;
  } else {
    auto* in = reinterpret_cast<sockaddr_in*>(&r.ifr_addr);
    in->sin_family = AF_INET;
    inet_pton(AF_INET, address, &in->sin_addr);
  }
  return ioctl(fd, request, &r) == 0;
}

// This thread (and the threads and processes it starts) into a new network namespace whose
// loopback is up and also answers on 127.0.0.2 (as "lo:1"). Empty on success, else why not.
// There is no way back; the executable holds this one test, so nothing else runs in it.
std::string enter_namespace_with_two_loopback_addresses() {
  if (unshare(CLONE_NEWNET) != 0) return std::string("unshare(CLONE_NEWNET): ") + std::strerror(errno);
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  const bool ok = fd >= 0 && set_interface(fd, "lo", SIOCSIFFLAGS, nullptr) &&
                  set_interface(fd, "lo:1", SIOCSIFADDR, "127.0.0.2") &&
                  set_interface(fd, "lo:1", SIOCSIFNETMASK, "255.0.0.0");
  if (fd >= 0) close(fd);
  return ok ? "" : std::string("setting up the namespace's loopback: ") + std::strerror(errno);
}

// What the projector's display shows, as the 8-bit grey the x11:// projector drew (it puts the
// pattern's grey in R, G and B): the light that reaches the served range camera's scene.
class DisplayLight {
 public:
  DisplayLight(const std::string& display, int width, int height)
      : display_(XOpenDisplay(display.c_str())), width_(width), height_(height) {}
  ~DisplayLight() {
    if (display_) XCloseDisplay(display_);
  }
  bool open() const { return display_ != nullptr; }
  // Called on the fake camera's thread only (Xlib without XInitThreads: one thread at a time).
  cv::Mat read() {
    XImage* image = XGetImage(display_, DefaultRootWindow(display_), 0, 0, width_, height_, AllPlanes, ZPixmap);
    cv::Mat grey(height_, width_, CV_8UC1, cv::Scalar(0));
    if (image == nullptr) return grey;
    if (image->bits_per_pixel == 32) {
      const cv::Mat bgrx(height_, width_, CV_8UC4, image->data, image->bytes_per_line);
      cv::extractChannel(bgrx, grey, 1);
    }
    XDestroyImage(image);
    return grey;
  }

 private:
  Display* display_;
  int width_, height_;
};

cv::Size rig_size(const Rig& rig, const std::string& device) {
  const CameraModel& m = rig.require(device).model;
  return {m.width(), m.height()};
}

sim::SimOptions sim_options() {
  sim::SimOptions options;
  options.rig.set_camera_size(320, 256);
  return options;
}

devices::FakeGigeOptions served_on(const std::string& address, const std::string& serial) {
  devices::FakeGigeOptions o;
  o.interface_address = address;
  o.serial = serial;
  o.frame_rate_hz = 200;  // in software-trigger mode the fake camera looks for a trigger once a period
  return o;
}

// The face the sim:// range camera of kSimUri sees (its neutral, at take 0's head pose, as
// sim/backend.cpp stages it): its true depth over the range camera, for grading only.
cv::Mat true_face_depth(sim::VirtualRig& rig) {
  const sim::Subject& subject = rig.subject();
  return rig.projected_scan(subject.surface(subject.face("neutral"), rig.head_pose(0, false))).true_depth();
}

sl::Decoded decoded_direct_scan() {
  auto range = devices::open_range_finder(kSimUri);
  const devices::ProjectorInfo p = range.projector->info();
  const auto sequence = sl::ScannerProfile{}.sequence_for(p.width, p.height);
  const sl::ScanFrames scan = sl::acquire_sequence(*range.camera, *range.projector, sequence);
  return sl::decode(scan.sequence, scan.images);
}

struct DepthError {
  double rms_m = 0;
  long decoded = 0, truth = 0;  // pixels with both depths; pixels with a true depth
};

DepthError depth_error(const cv::Mat& depth, const cv::Mat& truth) {
  DepthError e;
  double sum2 = 0;
  for (int y = 0; y < truth.rows; ++y)
    for (int x = 0; x < truth.cols; ++x) {
      const float t = truth.at<float>(y, x), d = depth.at<float>(y, x);
      if (std::isnan(t)) continue;
      ++e.truth;
      if (std::isnan(d)) continue;
      ++e.decoded;
      sum2 += double(d - t) * double(d - t);
    }
  e.rms_m = std::sqrt(sum2 / std::max(1L, e.decoded));
  return e;
}

TEST(CaptureGigeRig, TwoGigeCamerasAndAnX11ProjectorCaptureAColourSessionThatChecks) {
  if (!test::Xvfb::installed()) GTEST_SKIP() << "Xvfb not installed";
  if (const std::string why = enter_namespace_with_two_loopback_addresses(); !why.empty())
    GTEST_SKIP() << "no network namespace of its own (root is needed): " << why;
  test::ScratchDir dir("capture_gige_rig");
  sim::register_sim_backend();
  sim::VirtualRig truth_rig(sim_options());
  const fs::path rig_file = dir / "rig.yaml";
  write_rig_file(truth_rig.rig(), rig_file);

  // The projector's own resolution, so that nothing scales; the display outlives the servers,
  // whose range camera reads it until it stops.
  const cv::Size projector = rig_size(truth_rig.rig(), "range_projector");
  test::Xvfb screen(projector.width, projector.height);
  ASSERT_FALSE(screen.display().empty()) << "Xvfb did not start";
  auto light = std::make_shared<DisplayLight>(screen.display(), projector.width, projector.height);
  ASSERT_TRUE(light->open()) << screen.display();
  sim::GigeServedRig photo(kSimUri, sim::ServedCamera::photo, served_on("127.0.0.1", "FCPHOTO"));
  sim::GigeServedRig range(kSimUri, sim::ServedCamera::range, served_on("127.0.0.2", "FCRANGE"));
  ASSERT_EQ(range.projector()->info().width, projector.width);
  range.light_from([light] { return light->read(); });

  const std::string camera = photo.camera_uri() + "?trigger=software&pixel_format=bayer_rg8";
  // No settle time: Xvfb has drawn a pattern when the projector's show() returns (XSync), and the
  // server reads the display only when the trigger that follows arrives.
  const std::string rangefinder =
      range.camera_uri() + "?trigger=software&projector=x11://" + screen.display() + "%3Fsettle_ms%3D0";
  ASSERT_NO_FATAL_FAILURE(test::capture_quick_plan(rig_file, camera, rangefinder, dir / "session"));
  EXPECT_GE(photo.server().frames_served(), 4u) << "every take's photo came from the served photo camera";
  EXPECT_GT(range.server().frames_served(), 4u * 42) << "every take's scan came from the served range camera";

  const cv::Mat truth = true_face_depth(truth_rig);
  const sl::RangeGeometry geometry = sl::RangeGeometry::from_rig(truth_rig.rig());
  // The same face scanned by the sim:// range finder in this process, for what the GigE path costs.
  const DepthError direct = depth_error(sl::triangulate(decoded_direct_scan(), geometry).depth, truth);
  std::printf("sim:// in-process: depth RMS %.3f mm on %ld of %ld true-depth pixels\n", direct.rms_m * 1e3,
              direct.decoded, direct.truth);
  const session::Session s = session::read_session(dir / "session");
  for (const char* take : test::kQuickTakes) {
    ASSERT_NE(s.counted(take), nullptr) << take;
    const cv::Mat photo_png = read_image(s.photo_path(take));
    ASSERT_EQ(photo_png.type(), CV_8UC3) << take << ": photo.png is 8-bit colour";
    const cv::Scalar mean = cv::mean(photo_png);
    EXPECT_GT(mean[2] - mean[0], 10.0) << take << ": skin is redder than it is blue";
    EXPECT_EQ(s.counted(take)->qa.at("face_found"), 1.0) << take;
    // The capture's own QA sees the scan cover the face: 0.55 at 320x256 with the scanner's
    // default fringe limit (docs/accuracy.md, "QA per take"), 0 for a scan that does not decode.
    const double coverage = s.counted(take)->qa.at("range_coverage");
    std::printf("%s: QA range coverage %.3f\n", take, coverage);
    EXPECT_GT(coverage, 0.4) << take;

    const sl::ScanFrames frames = sl::read_scan_frames(s.scan_path(take));
    const sl::RangeScan scan = sl::triangulate(sl::decode(frames.sequence, frames.images), geometry);
    ASSERT_EQ(scan.depth.size(), truth.size()) << take;
    const DepthError e = depth_error(scan.depth, truth);
    std::printf("%s: depth RMS %.3f mm on %ld of %ld true-depth pixels\n", take, e.rms_m * 1e3, e.decoded, e.truth);
    // Tolerances (docs/accuracy.md, "Both devices over GigE Vision"): the GigE path may cost
    // nothing but the sensor noise of other frames, so the scan must decode as many pixels as the
    // in-process scan (within 2 %) and lie as close to the truth (within 0.1 mm RMS; 0.34-0.37 mm
    // seen). A frame lit by the wrong pattern, a display read before the projector drew, or a
    // damaged frame moves depth by centimetres or stops whole areas decoding.
    EXPECT_LT(e.rms_m, direct.rms_m + 0.1e-3) << take;
    EXPECT_GT(e.decoded, 0.98 * direct.decoded) << take;
  }
}

}  // namespace
}  // namespace facecap
