// facecap scan end to end over replay:// of a rendered scan: a plane at 0.7 m seen by a distorted
// range camera under a distorted projector, rendered by sampling each pattern where the projector
// lights the plane (no other simulator involved). depth.tiff against the true depth, points.ply read
// back by PCL, the raw frames re-scanned identically.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>

#include "facecap/core/image_io.h"
#include "facecap/core/look_at.h"
#include "facecap/core/rig.h"
#include "facecap/structured_light/scan_frames.h"
#include "facecap/structured_light/scanner.h"
#include "test_support.h"

namespace sl = facecap::structured_light;
namespace fs = std::filesystem;
using facecap::CameraModel;
using facecap::Rigid3d;

namespace {

facecap::Rig test_rig() {
  auto toward = [](const Eigen::Vector3d& position) { return facecap::looking_at(position, {0, 0, 0.7}); };
  facecap::Rig rig;
  rig.devices.push_back({"range_camera", facecap::DeviceKind::camera,
                         CameraModel(320, 256, {560, 560, 160.3, 127.8, -0.1, 0.15, 0.0005, -0.0003, 0}),
                         toward({-0.12, 0, 0}), {}, {}, {}});
  rig.devices.push_back({"range_projector", facecap::DeviceKind::projector,
                         CameraModel(512, 384, {560, 560, 255.5, 340.0, 0.02, -0.01, 0, 0, 0}), toward({0.13, 0.02, 0}),
                         {}, {}, {}});
  return rig;
}

// Renders the sequence as the range camera sees it on the rig-frame plane z = 0.7 m; returns the
// true depth (camera frame z) per camera pixel, NaN off the lit plane.
cv::Mat render_plane_scan(const facecap::Rig& rig, const sl::PatternSequence& seq, const fs::path& dir) {
  const auto& cam = rig.require("range_camera");
  const auto& proj = rig.require("range_projector");
  const Rigid3d projector_from_camera = proj.rig_from_device.inverse() * cam.rig_from_device;
  const cv::Size size(cam.model.width(), cam.model.height());
  cv::Mat mapx(size, CV_32FC1, cv::Scalar(-100)), mapy(size, CV_32FC1, cv::Scalar(-100));
  cv::Mat depth(size, CV_32FC1, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  const Eigen::Matrix3d R = cam.rig_from_device.rotation.toRotationMatrix();
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const auto ray = cam.model.unproject({double(x), double(y)});
      const double t = (0.7 - cam.rig_from_device.translation.z()) / (R * *ray).z();
      const Eigen::Vector3d p = *ray * t;
      const auto pix = proj.model.project(projector_from_camera * p);
      if (!pix || !proj.model.in_image(*pix)) continue;
      mapx.at<float>(y, x) = float(pix->x());
      mapy.at<float>(y, x) = float(pix->y());
      depth.at<float>(y, x) = float(p.z());
    }
  std::vector<cv::Mat> frames;
  cv::RNG rng(7);
  for (int i = 0; i < seq.size(); ++i) {
    cv::Mat seen, noisy(size, CV_32FC1), out;
    cv::remap(seq.render(i), seen, mapx, mapy, cv::INTER_LINEAR, cv::BORDER_CONSTANT, 0);
    seen.convertTo(noisy, CV_32F);
    // Half a grey level of sensor noise: it also breaks the exact ties between a pattern and its
    // inverse that remap's 1/32 px interpolation grid makes at stripe edges.
    cv::Mat noise(size, CV_32FC1);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, 0.5);
    noisy += noise;
    noisy.convertTo(out, CV_16U, 0.8 * 257, 10 * 257);  // 16-bit camera, some ambient light
    frames.push_back(out);
  }
  sl::write_scan_frames(dir, seq, frames);
  return depth;
}

}  // namespace

// With 8-step phase at period 16 the projector coordinate is good to a few hundredths of a pixel
// (8-bit patterns, bilinear sampling); one projector pixel is ~1.8 mm of depth at 0.7 m in this
// small rig, so 0.2 mm RMS is a bound with margin, and at least 97 % of the lit plane must come out.
TEST(ScanCli, ReplayedRenderedPlaneScan) {
  facecap::test::ScratchDir dir("sl_scan_cli");
  const facecap::Rig rig = test_rig();
  facecap::write_rig_file(rig, dir / "rig.yaml");
  sl::SequenceOptions o;
  o.width = 512;
  o.height = 384;
  o.phase_steps = 8;
  o.phase_period = 16;
  const cv::Mat truth = render_plane_scan(rig, sl::make_sequence(o), dir / "recorded");

  const auto r = facecap::test::run_facecap({"--json", "scan", "--rangefinder", "replay://" + (dir / "recorded").string(),
                                             "--rig", (dir / "rig.yaml").string(), "--out", (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const cv::Mat depth = facecap::read_image(dir / "out" / "depth.tiff");
  ASSERT_EQ(depth.type(), CV_32FC1);
  double sum2 = 0;
  long n = 0, lit = 0;
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x) {
      const float t = truth.at<float>(y, x), d = depth.at<float>(y, x);
      // The plane's outermost ring of lit pixels is half lit: leave it out of the count.
      if (std::isnan(t) || x < 2 || y < 2 || x > depth.cols - 3 || y > depth.rows - 3) continue;
      ++lit;
      if (std::isnan(d)) continue;
      ++n;
      sum2 += double(d - t) * double(d - t);
    }
  const double rms = std::sqrt(sum2 / std::max(1L, n));
  std::cout << "plane depth RMS " << rms * 1e3 << " mm over " << n << " of " << lit << " lit pixels\n";
  EXPECT_LT(rms, 0.2e-3);
  EXPECT_GT(n, 0.97 * lit);

  pcl::PointCloud<pcl::PointXYZINormal> cloud;
  ASSERT_EQ(pcl::io::loadPLYFile((dir / "out" / "points.ply").string(), cloud), 0);
  EXPECT_GT(static_cast<long>(cloud.size()), 0.95 * n);
  double worst_z = 0;
  for (const auto& p : cloud) worst_z = std::max(worst_z, std::abs(p.z - 0.7));  // rig frame: the plane z = 0.7
  EXPECT_LT(worst_z, 2e-3);

  // The scan folder holds the raw frames: scanning it again gives the same depth, bit for bit.
  const auto again = facecap::test::run_facecap({"scan", "--rangefinder", "replay://" + (dir / "out").string(), "--rig",
                                                 (dir / "rig.yaml").string(), "--out", (dir / "again").string()});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const cv::Mat depth2 = facecap::read_image(dir / "again" / "depth.tiff");
  EXPECT_EQ(std::memcmp(depth.data, depth2.data, depth.total() * depth.elemSize()), 0);
}

TEST(ScanCli, BadRigOrDeviceExitsWithOneLine) {
  facecap::test::ScratchDir dir("sl_scan_cli_bad");
  facecap::Rig rig = test_rig();
  rig.devices.pop_back();  // no range_projector
  facecap::write_rig_file(rig, dir / "rig.yaml");
  auto r = facecap::test::run_facecap({"scan", "--rangefinder", "replay://" + (dir / "none").string(), "--rig",
                                       (dir / "rig.yaml").string(), "--out", (dir / "out").string()});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_EQ(r.err_lines().size(), 1u);
  facecap::write_rig_file(test_rig(), dir / "rig.yaml");
  r = facecap::test::run_facecap({"scan", "--rangefinder", "replay://" + (dir / "none").string(), "--rig",
                                  (dir / "rig.yaml").string(), "--out", (dir / "out").string()});
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_EQ(r.err_lines().size(), 1u);
}

// The library's scanner with its defaults is the command's: process_scan over the frames `facecap
// scan` recorded gives its depth.tiff bit for bit, so capture and fusion scanning through the
// library get what the command gives.
TEST(ScanCli, LibraryDefaultsAreTheCommands) {
  facecap::test::ScratchDir dir("sl_scan_library");
  const facecap::Rig rig = test_rig();
  facecap::write_rig_file(rig, dir / "rig.yaml");
  const sl::ScannerProfile profile;
  render_plane_scan(rig, profile.sequence_for(512, 384), dir / "recorded");
  const auto r = facecap::test::run_facecap({"scan", "--rangefinder", "replay://" + (dir / "recorded").string(), "--rig",
                                             (dir / "rig.yaml").string(), "--out", (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const cv::Mat command_depth = facecap::read_image(dir / "out" / "depth.tiff");

  const sl::ProcessedScan library = sl::process_scan(sl::read_scan_frames(dir / "recorded"), rig, profile);
  ASSERT_EQ(library.range.depth.size(), command_depth.size());
  ASSERT_EQ(library.range.depth.type(), command_depth.type());
  EXPECT_GT(library.range.point_count(), 0);
  // NaN != NaN, so the comparison is of the bytes.
  EXPECT_EQ(std::memcmp(library.range.depth.data, command_depth.data, command_depth.total() * command_depth.elemSize()), 0);
}

