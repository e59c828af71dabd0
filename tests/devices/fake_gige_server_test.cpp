// The fake GigE camera that serves given images (fake_gige_server.h), checked end to end through
// aravis:// over real GigE Vision on 127.0.0.1: every delivered frame is exactly one of the
// images put in, in the order put in. RESOURCE_LOCK gige_loopback: it needs GVCP port 3956.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "child_process.h"
#include "facecap/core/assets.h"
#include "facecap/core/error.h"
#include "facecap/core/image_io.h"
#include "facecap/devices/aravis.h"
#include "facecap/devices/fake_gige_server.h"
#include "test_support.h"

namespace facecap::devices {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

// Three real camera frames (crops of the Gray-code capture: stripes of different widths, so no
// two are alike) written as the server's input folder.
std::vector<cv::Mat> write_inputs(const fs::path& dir) {
  const fs::path capture = test::shared_data() / "structured_light/procam-graycode/capture_0";
  std::vector<cv::Mat> images;
  for (int i = 0; i < 3; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "graycode_%02d.png", 2 + 3 * i);
    cv::Mat crop = read_image(capture / name)(cv::Rect(200, 100, 320, 256)).clone();
    if (crop.type() != CV_8UC1) crop.convertTo(crop, CV_8U, 1.0 / 257);
    std::snprintf(name, sizeof name, "%03d.png", i);
    write_image(dir / name, crop);
    images.push_back(crop);
  }
  return images;
}

int which(const cv::Mat& frame, const std::vector<cv::Mat>& images) {
  for (std::size_t i = 0; i < images.size(); ++i)
    if (frame.size() == images[i].size() && frame.type() == images[i].type() &&
        cv::norm(frame, images[i], cv::NORM_INF) == 0)
      return static_cast<int>(i);
  return -1;
}

bool wait_listed(const std::string& uri) {
  auto backend = make_aravis_backend();
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (std::chrono::steady_clock::now() < deadline)
    for (const auto& d : backend->enumerate())
      if (d.uri == uri) return true;
  return false;
}

TEST(FakeGigeServer, DeliversExactlyThePixelsPutInInOrder) {
  FACECAP_SKIP_WITHOUT_SHARED_DATA("structured_light/procam-graycode/capture_0");
  test::ScratchDir dir("fake-gige");
  const auto images = write_inputs(dir.path());
  cv::Size size;
  FakeGigeOptions options;
  options.serial = "FCSRV" + std::to_string(::getpid() % 10000);
  auto source = png_folder_source(dir.path(), &size);
  options.width = size.width;
  options.height = size.height;
  options.frame_rate_hz = 50;
  FakeGigeServer server(options, source);
  ASSERT_TRUE(wait_listed(server.uri()));
  auto camera = make_aravis_backend()->open_camera(parse_device_uri(server.uri()));
  EXPECT_EQ(camera->info().serial, options.serial);
  camera->start(4);
  std::optional<std::pair<std::uint64_t, int>> first;
  for (int i = 0; i < 9; ++i) {
    const Frame f = camera->next_frame(3000ms);
    ASSERT_EQ(f.image.size(), size);
    const int k = which(f.image, images);
    ASSERT_GE(k, 0) << "frame " << f.meta.sequence << " is none of the images";
    if (!first) first = {f.meta.sequence, k};
    // Image i % 3 goes out as the i-th frame: the image index follows the sequence number.
    EXPECT_EQ(static_cast<std::uint64_t>(k), (first->second + f.meta.sequence - first->first) % 3);
  }
  camera->stop();
  EXPECT_GE(server.frames_served(), 9u);
}

TEST(FakeGigeServer, TheToolServesAFolderToSnap) {
  FACECAP_SKIP_WITHOUT_SHARED_DATA("structured_light/procam-graycode/capture_0");
  test::ScratchDir dir("fake-gige-tool");
  const auto images = write_inputs(dir.path());
  const std::string serial = "FCTOOL" + std::to_string(::getpid() % 10000);
  test::ChildProcess server(fs::path(FACECAP_TEST_BUILD_DIR) / "facecap-fake-gige",
                            {"--images", dir.path().string(), "--serial", serial});
  const std::string uri = "aravis://Aravis-Fake-" + serial;
  ASSERT_TRUE(wait_listed(uri));
  const auto r = test::run_facecap({"snap", "--camera", uri, "--out", (dir / "snap.png").string()}, 30);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GE(which(read_image(dir / "snap.png"), images), 0);
}

// Colour frames: crops of the head scan's albedo map (shipped in assets/), 160x128 so that one
// RGB8 frame fits the kernel's default receive buffer on loopback (docs/devices.md). A client that
// picks RGB8 in the URI gets them back exactly; one that picks Mono8 gets their BT.601 grey.
TEST(FakeGigeServer, TheToolServesColourFramesInTheFormatTheClientPicks) {
  test::ScratchDir dir("fake-gige-colour");
  const cv::Mat albedo = read_image(asset_path("face/leeperrysmith-head/Map-COL.jpg"));
  std::vector<cv::Mat> colour, grey;
  for (int i = 0; i < 2; ++i) {
    colour.push_back(albedo(cv::Rect(300 + 300 * i, 400, 160, 128)).clone());
    write_image(dir / ("00" + std::to_string(i) + ".png"), colour.back());
    cv::Mat g;
    cv::cvtColor(colour.back(), g, cv::COLOR_BGR2GRAY);
    grey.push_back(g);
  }
  const std::string serial = "FCCOLT" + std::to_string(::getpid() % 10000);
  test::ChildProcess server(fs::path(FACECAP_TEST_BUILD_DIR) / "facecap-fake-gige",
                            {"--images", dir.path().string(), "--serial", serial});
  const std::string uri = "aravis://Aravis-Fake-" + serial;
  ASSERT_TRUE(wait_listed(uri));
  const auto rgb =
      test::run_facecap({"snap", "--camera", uri + "?pixel_format=rgb8", "--out", (dir / "rgb.png").string()}, 30);
  ASSERT_EQ(rgb.exit_code, 0) << rgb.err;
  const cv::Mat snapped = read_image(dir / "rgb.png");
  ASSERT_EQ(snapped.type(), CV_8UC3);
  EXPECT_GE(which(snapped, colour), 0) << "the RGB8 still is none of the colour frames";
  // A camera keeps the format it was last set to, across connections: Mono8 is asked for again.
  const auto mono =
      test::run_facecap({"snap", "--camera", uri + "?pixel_format=mono8", "--out", (dir / "mono.png").string()}, 30);
  ASSERT_EQ(mono.exit_code, 0) << mono.err;
  const cv::Mat mono_still = read_image(dir / "mono.png");
  EXPECT_EQ(mono_still.type(), CV_8UC1);
  EXPECT_GE(which(mono_still, grey), 0) << "the Mono8 still is none of the frames' greys";
  const auto bad =
      test::run_facecap({"snap", "--camera", uri + "?pixel_format=purple8", "--out", (dir / "x.png").string()}, 30);
  EXPECT_EQ(bad.exit_code, 2) << bad.err;
  EXPECT_EQ(bad.err_lines().size(), 1u) << bad.err;
}

TEST(FakeGigeServer, BadInputsAreTypedErrors) {
  test::ScratchDir dir("fake-gige-bad");
  try {
    png_folder_source(dir.path());
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::file_not_found);
  }
  write_image(dir / "a.png", cv::Mat(8, 8, CV_8UC1, cv::Scalar(1)));
  write_image(dir / "b.png", cv::Mat(9, 8, CV_8UC1, cv::Scalar(1)));
  try {
    png_folder_source(dir.path());
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::inconsistent);
  }
  FakeGigeOptions options;
  options.frame_rate_hz = 0;
  std::string why;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_FALSE(why.empty());
}

}  // namespace
}  // namespace facecap::devices
