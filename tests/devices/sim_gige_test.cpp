// The virtual rig served over real GigE Vision on 127.0.0.1 (sim/gige_source.h) and received
// through facecap's aravis:// backend: a whole range scan (the virtual projector lights each
// pattern, the aravis:// camera is triggered and streams the sim's frame of it) decodes and
// triangulates, with the true rig, to the sim's true depth; and a still of the photo camera is
// the sim's own frame pixel for pixel, in grey and, for a client choosing RGB8 or a Bayer format,
// in colour. RESOURCE_LOCK gige_loopback: the server binds GVCP port 3956.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <unistd.h>

#include "facecap/core/error.h"
#include "facecap/core/rig.h"
#include "facecap/devices/aravis.h"
#include "facecap/devices/paired_range_finder.h"
#include "facecap/sim/backend.h"
#include "facecap/sim/gige_source.h"
#include "facecap/sim/virtual_rig.h"
#include "facecap/structured_light/acquire.h"
#include "facecap/structured_light/decode.h"
#include "facecap/structured_light/triangulate.h"
#include "projector_sight.h"

namespace facecap {
namespace {

using namespace std::chrono_literals;
namespace sl = structured_light;

// A small sensor keeps the 42-frame scan to a few seconds; the plane is the target whose whole
// surface the projector lights, so every true-depth pixel can be checked.
constexpr int kWidth = 320, kHeight = 256;
constexpr std::uint64_t kSeed = 5;
const std::string kSimUri = "sim://rig?size=320x256&target=plane&seed=5";

std::string unique_serial(const std::string& prefix) { return prefix + std::to_string(::getpid() % 10000); }

bool wait_listed(devices::Backend& backend, const std::string& uri) {
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (std::chrono::steady_clock::now() < deadline)
    for (const auto& d : backend.enumerate())
      if (d.uri == uri) return true;
  return false;
}

// The true-depth pixels the projector lights (their surface point projects into its image, true
// rig): only those can be decoded. On a plane nothing shadows the light, so no visibility test.
cv::Mat lit_by_projector(const cv::Mat& truth, const Rig& rig) {
  const test::RangeProjectorSight sight(rig);
  cv::Mat lit(truth.size(), CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < truth.rows; ++y)
    for (int x = 0; x < truth.cols; ++x)
      if (sight.at(x, y, truth.at<float>(y, x))) lit.at<uchar>(y, x) = 255;
  return lit;
}

double mean_abs_difference(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  const cv::Scalar m = cv::mean(diff);
  return (m[0] + m[1] + m[2]) / 3;
}

devices::FakeGigeOptions server_options(const std::string& serial) {
  devices::FakeGigeOptions o;
  o.serial = unique_serial(serial);
  // In software-trigger mode the fake camera looks for a trigger once per period: 10 ms.
  o.frame_rate_hz = 100;
  return o;
}

// Decodes and triangulates `frames` of the plane with the true rig and compares with its true
// depth: at most 1 mm RMS, on at least `min_coverage` of the pixels the projector lights.
void expect_true_depth(const sl::ScanFrames& frames, double min_coverage) {
  sim::SimOptions options;
  options.seed = kSeed;
  options.rig.set_camera_size(kWidth, kHeight);
  sim::VirtualRig truth_rig(options);
  const cv::Mat truth = truth_rig.projected_scan(truth_rig.plane_surface()).true_depth();
  const sl::Decoded decoded = sl::decode(frames.sequence, frames.images);
  const sl::RangeScan scan = sl::triangulate(decoded, sl::RangeGeometry::from_rig(truth_rig.rig()));
  ASSERT_EQ(scan.depth.size(), truth.size());
  const cv::Mat lit = lit_by_projector(truth, truth_rig.rig());
  long truth_pixels = 0, both = 0;
  double sum2 = 0;
  for (int y = 0; y < truth.rows; ++y)
    for (int x = 0; x < truth.cols; ++x) {
      const float t = truth.at<float>(y, x), d = scan.depth.at<float>(y, x);
      if (std::isnan(t) || !lit.at<uchar>(y, x)) continue;
      ++truth_pixels;
      if (std::isnan(d)) continue;
      ++both;
      sum2 += double(d - t) * double(d - t);
    }
  const double rms_m = std::sqrt(sum2 / std::max(1L, both));
  std::cout << decoded.summary.FullReport() << "depth RMS " << rms_m * 1e3 << " mm on " << both << " of " << truth_pixels << " true-depth pixels the projector lights\n";
  ASSERT_GT(truth_pixels, kWidth * kHeight / 4);  // the plane fills a good part of the view
  // Tolerances (a mono camera): the sim accuracy test (structured_light) holds this plane to 0.5 mm RMS and 97 %
  // coverage at 1280x1024. Here a camera pixel is 4x wider and spans about three projector columns
  // of the finest Gray planes, which then average to grey: the decoder marks such pixels uncertain
  // (about 16 % of the lit ones) instead of guessing, and the rest decode a little coarser (0.6 mm
  // RMS seen). 1 mm RMS and 75 % coverage still fail at once for a frame of the wrong pattern, a
  // shifted or damaged image, or a wrong rig, each of which moves depth by centimetres or stops
  // decoding. (The mono camera's frames are also checked to be the sim's own, bit for bit.)
  EXPECT_LT(rms_m, 1.0e-3);
  EXPECT_GT(both, min_coverage * truth_pixels);
}

TEST(SimOverGige, ARangeScanThroughAravisIsTheSimsScanAndMatchesItsTrueDepth) {
  sim::GigeServedRig served(kSimUri, sim::ServedCamera::range, server_options("FCRNG"));
  auto backend = devices::make_aravis_backend();
  ASSERT_TRUE(wait_listed(*backend, served.camera_uri()));
  auto rf = devices::pair_range_finder(backend->open_camera(devices::parse_device_uri(served.camera_uri())),
                                       served.projector());
  sl::SequenceOptions so;
  so.width = rf.projector->info().width;
  so.height = rf.projector->info().height;
  const sl::PatternSequence sequence = sl::make_sequence(so);
  sl::AcquisitionOptions acquisition;
  acquisition.frame_timeout = 5000ms;
  // acquire_sequence checks every frame's pattern index: a frame of the wrong pattern fails here.
  const sl::ScanFrames over_gige = sl::acquire_sequence(*rf.camera, *rf.projector, sequence, acquisition);
  const devices::StreamStats stats = rf.camera->stream_stats();
  EXPECT_EQ(stats.frames_delivered, static_cast<std::uint64_t>(sequence.size()));
  EXPECT_EQ(stats.frames_incomplete, 0u);

  // The same scan straight from sim:// (same URI, so the same seeds), after the one frame the
  // server rendered before serving: the frames must be identical, bit for bit.
  auto direct = devices::open_range_finder(kSimUri);
  direct.camera->start(1);
  direct.camera->next_frame(5000ms);
  direct.camera->stop();
  const sl::ScanFrames reference = sl::acquire_sequence(*direct.camera, *direct.projector, sequence, acquisition);
  ASSERT_EQ(over_gige.images.size(), reference.images.size());
  for (std::size_t i = 0; i < reference.images.size(); ++i) {
    ASSERT_EQ(over_gige.images[i].size(), cv::Size(kWidth, kHeight));
    ASSERT_EQ(cv::norm(over_gige.images[i], reference.images[i], cv::NORM_INF), 0) << "pattern " << i;
  }

  expect_true_depth(over_gige, 0.75);
}

// A Bayer range camera: the served range frames go out as a BayerRG8 mosaic, the backend
// demosaics them, and the acquisition turns them grey (docs/devices.md, "Pixel formats"), so the
// scan is stored grey and decodes to the plane's true depth as the mono camera's does.
TEST(SimOverGige, ABayerRangeCameraScansInGreyToTheTrueDepth) {
  sim::GigeServedRig served(kSimUri, sim::ServedCamera::range, server_options("FCBAY"));
  auto backend = devices::make_aravis_backend();
  ASSERT_TRUE(wait_listed(*backend, served.camera_uri()));
  auto camera = backend->open_camera(devices::parse_device_uri(served.camera_uri() + "?pixel_format=bayer_rg8"));
  auto rf = devices::pair_range_finder(std::move(camera), served.projector());
  sl::SequenceOptions so;
  so.width = rf.projector->info().width;
  so.height = rf.projector->info().height;
  sl::AcquisitionOptions acquisition;
  acquisition.frame_timeout = 5000ms;
  const sl::ScanFrames scan = sl::acquire_sequence(*rf.camera, *rf.projector, sl::make_sequence(so), acquisition);
  for (const cv::Mat& image : scan.images) ASSERT_EQ(image.type(), CV_8UC1);
  // Demosaicing blurs the finest Gray planes further (each colour is sampled every other pixel):
  // 0.84 mm RMS on 76 % of the lit pixels, against the mono camera's 0.62 mm on 98 %
  // (docs/accuracy.md). Held to 1 mm and 70 %: a frame of the wrong pattern or a damaged one
  // still moves depth by centimetres or stops decoding.
  expect_true_depth(scan, 0.70);
}

TEST(SimOverGige, AStillOfThePhotoCameraThroughAravisIsTheSimsFramePixelForPixel) {
  const std::string uri = "sim://rig?size=320x256&seed=5";
  sim::GigeServedRig served(uri, sim::ServedCamera::photo, server_options("FCPHO"));
  auto backend = devices::make_aravis_backend();
  ASSERT_TRUE(wait_listed(*backend, served.camera_uri()));
  // Software trigger: exactly one frame is rendered and sent for the still.
  auto camera = backend->open_camera(devices::parse_device_uri(served.camera_uri() + "?trigger=software"));
  const devices::Frame still = camera->capture(5000ms);
  EXPECT_EQ(still.meta.pixel_format, devices::PixelFormat::mono8);

  auto direct = devices::open_camera(uri);
  direct->set_pixel_format(devices::PixelFormat::mono8);
  direct->capture(5000ms);  // the frame the server rendered before serving
  const devices::Frame reference = direct->capture(5000ms);
  ASSERT_EQ(reference.image.type(), CV_8UC1);
  ASSERT_EQ(still.image.size(), reference.image.size());
  EXPECT_EQ(cv::norm(still.image, reference.image, cv::NORM_INF), 0);
  EXPECT_GT(cv::mean(reference.image)[0], 5);  // not a black frame on both sides
  EXPECT_THROW(served.projector(), Error);
}

// A colour client: the served photo camera sends the sim's colour photo as the pixel format the
// URI chose, and the aravis:// backend demosaics or reorders it back to BGR. One served camera,
// opened once per format; the sim:// camera of the same URI renders the same frames in the same
// order (its frame 0 is the one the server rendered before serving).
TEST(SimOverGige, ColourPhotosThroughAravisAreTheSimsColourPhotoInEveryFormat) {
  const std::string uri = "sim://rig?size=320x256&seed=5";
  sim::GigeServedRig served(uri, sim::ServedCamera::photo, server_options("FCCOL"));
  auto backend = devices::make_aravis_backend();
  ASSERT_TRUE(wait_listed(*backend, served.camera_uri()));
  auto direct = devices::open_camera(uri);
  direct->set_pixel_format(devices::PixelFormat::bgr8);
  direct->capture(5000ms);
  struct Case {
    devices::PixelFormat format;
    double tolerance;  // mean absolute difference over the channels, in 8-bit levels
    cv::Size size;     // the region the client asks for (the server sends the frame's top-left)
  };
  const Case cases[] = {
      // RGB8 is a byte reorder: exact. It is asked for at 160x128: a 320x256 RGB8 frame (240 KB)
      // overflows the kernel's default receive buffer (net.core.rmem_default, 208 KB) on loopback
      // before Aravis enlarges it, which it does only once the first frame arrives (docs/devices.md).
      {devices::PixelFormat::rgb8, 0.0, {160, 128}},
      // Bilinear demosaicing of the rendered face costs 1.25 levels on average here (measured; the
      // error sits at edges), bounded at 3; a wrong Bayer phase swaps red and blue, tens of levels.
      {devices::PixelFormat::bayer_rg8, 3.0, {320, 256}},
      {devices::PixelFormat::bayer_bg8, 3.0, {320, 256}}};
  for (const Case& c : cases) {
    const std::string name(devices::to_string(c.format));
    auto camera = backend->open_camera(devices::parse_device_uri(
        served.camera_uri() + "?trigger=software&pixel_format=" + name + "&width=" + std::to_string(c.size.width) +
        "&height=" + std::to_string(c.size.height)));
    const devices::Frame still = camera->capture(5000ms);
    camera.reset();
    const cv::Mat reference = direct->capture(5000ms).image(cv::Rect({0, 0}, c.size));
    EXPECT_EQ(still.meta.pixel_format, c.format) << name;
    ASSERT_EQ(still.image.type(), CV_8UC3) << name;
    ASSERT_EQ(still.image.size(), c.size) << name;
    const double error = mean_abs_difference(still.image, reference);
    std::printf("%s: mean |served - sim| %.3f levels\n", name.c_str(), error);
    EXPECT_LE(error, c.tolerance) << name;
    cv::Mat swapped;
    cv::cvtColor(reference, swapped, cv::COLOR_BGR2RGB);
    EXPECT_GT(mean_abs_difference(still.image, swapped), 2 * c.tolerance + 1) << name << ": red and blue told apart";
  }
  try {
    backend->open_camera(devices::parse_device_uri(served.camera_uri() + "?pixel_format=purple8"));
    FAIL() << "an unknown pixel format was taken";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::usage) << e.what();
  }
  try {
    backend->open_camera(devices::parse_device_uri(served.camera_uri() + "?pixel_format=yuyv"));
    FAIL() << "a pixel format the camera does not offer was taken";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::unsupported_setting) << e.what();
  }
}

TEST(SimOverGige, TheAravisRangeFinderUriPairsTheCameraWithTheNamedProjector) {
  sim::GigeServedRig served(kSimUri, sim::ServedCamera::range, server_options("FCURI"));
  auto backend = devices::make_aravis_backend();
  ASSERT_TRUE(wait_listed(*backend, served.camera_uri()));
  devices::register_backend(devices::make_aravis_backend());
  sim::register_sim_backend();
  // The projector this URI opens is a sim projector of its own (not the served scene's), so
  // only the pairing is checked here: frames carry the index of the pattern lit at the trigger.
  auto rf = devices::open_range_finder(served.camera_uri() + "?projector=sim://rig%3Ftarget%3Dplane");
  ASSERT_TRUE(rf.camera && rf.projector);
  EXPECT_EQ(rf.camera->info().uri, served.camera_uri());
  const auto p = rf.projector->info();
  rf.camera->set_trigger(devices::TriggerSource::software);
  rf.camera->start(2);
  for (int index : {7, 3}) {
    rf.projector->show(cv::Mat(p.height, p.width, CV_8U, cv::Scalar(index * 20)), index);
    rf.camera->trigger_software();
    EXPECT_EQ(rf.camera->next_frame(5000ms).meta.pattern_index, index);
  }
  rf.camera->stop();
  try {
    devices::open_range_finder(served.camera_uri());
    FAIL() << "an Aravis camera without a projector is no range finder";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::unsupported_setting);
  }
}

}  // namespace
}  // namespace facecap
